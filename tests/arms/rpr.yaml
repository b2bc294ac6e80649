name: rpr
joints:
  - {type: revolute, a: 0, alpha: -pi/2, d: 0.3}
  - {type: prismatic, a: 0, alpha: pi/2, d: 0.2, limits: [0, 1]}
  - {type: revolute, a: 0.1, alpha: 0, d: 0}
