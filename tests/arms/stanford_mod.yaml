name: stanford_mod
convention: modified
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0.4}
  - {type: revolute, alpha: -pi/2, a: 0, d: 0.15}
  - {type: prismatic, alpha: pi/2, a: 0, d: 0.1, limits: [0, 1]}
  - {type: revolute, alpha: 0, a: 0, d: 0}
  - {type: revolute, alpha: -pi/2, a: 0, d: 0}
  - {type: revolute, alpha: pi/2, a: 0, d: 0}
