name: scara_mod
convention: modified
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0.4}
  - {type: revolute, alpha: 0, a: 0.325, d: 0}
  - {type: prismatic, alpha: 0, a: 0.275, d: 0, limits: [-0.3, 0.0]}
  - {type: revolute, alpha: 0, a: 0, d: 0}
