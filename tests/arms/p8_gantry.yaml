# roboticstoolbox's P8-style arm: a PUMA 560 on a two-axis gantry (x then y): eight joints for a pose, two free.
name: p8_gantry
parameters: {a2: 0.4318, a3: 0.0203, d3: 0.15005, d4: 0.4318}
joints:
  - {type: prismatic, a: 0, alpha: -pi/2, d: 0, theta: -pi/2, limits: [0.0, 1.0]}
  - {type: prismatic, a: 0, alpha: pi/2,  d: 0, theta: -pi/2, limits: [0.0, 1.0]}
  - {a: 0,  alpha: pi/2,  d: 0,  theta: 0}
  - {a: a2, alpha: 0,     d: 0,  theta: 0}
  - {a: a3, alpha: -pi/2, d: d3, theta: 0}
  - {a: 0,  alpha: pi/2,  d: d4, theta: 0}
  - {a: 0,  alpha: -pi/2, d: 0,  theta: 0}
  - {a: 0,  alpha: 0,     d: 0,  theta: 0}
