# Stanford arm (Spong, Table 3.4): RRP positioning with a spherical wrist; d3 is prismatic.
name: stanford
convention: standard
parameters: {d2: 0.154, d6: 0.263}
joints:
  - {type: revolute,  a: 0, alpha: -pi/2, d: 0,  theta: 0}
  - {type: revolute,  a: 0, alpha: pi/2,  d: d2, theta: 0}
  - {type: prismatic, a: 0, alpha: 0,     d: 0,  theta: 0, limits: [0.1, 1.0]}
  - {type: revolute,  a: 0, alpha: -pi/2, d: 0,  theta: 0}
  - {type: revolute,  a: 0, alpha: pi/2,  d: 0,  theta: 0}
  - {type: revolute,  a: 0, alpha: 0,     d: d6, theta: 0}
