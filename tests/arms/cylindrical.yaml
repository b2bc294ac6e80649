name: cylindrical
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0.5}
  - {type: prismatic, a: 0, alpha: -pi/2, d: 0, limits: [0, 1]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, limits: [0, 1]}
