name: prrr
joints:
  - {type: prismatic, a: 0, alpha: 0, d: 0.2, limits: [0, 1]}
  - {type: revolute, a: 0.4, alpha: 0, d: 0}
  - {type: revolute, a: 0.3, alpha: 0, d: 0}
  - {type: revolute, a: 0.1, alpha: 0, d: 0}
