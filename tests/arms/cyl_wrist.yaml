name: cyl_wrist
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0.4}
  - {type: prismatic, a: 0, alpha: -pi/2, d: 0, limits: [0, 1]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, limits: [0.1, 1]}
  - {type: revolute, a: 0, alpha: -pi/2, d: 0}
  - {type: revolute, a: 0, alpha: pi/2, d: 0}
  - {type: revolute, a: 0, alpha: 0, d: 0.12}
