name: stanford_bt
parameters: {d2: 0.154, d6: 0.263}
base: [[0,-1,0,0.5],[1,0,0,0.2],[0,0,1,0.8],[0,0,0,1]]
tool: [[1,0,0,0],[0,0,-1,0],[0,1,0,0.12],[0,0,0,1]]
joints:
  - {type: revolute,  a: 0, alpha: -pi/2, d: 0}
  - {type: revolute,  a: 0, alpha: pi/2,  d: d2}
  - {type: prismatic, a: 0, alpha: 0,     d: 0.2, limits: [0.0, 1.0]}
  - {type: revolute,  a: 0, alpha: -pi/2, d: 0}
  - {type: revolute,  a: 0, alpha: pi/2,  d: 0}
  - {type: revolute,  a: 0, alpha: 0,     d: d6}
