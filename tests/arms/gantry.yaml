name: gantry
joints:
  - {type: prismatic, a: 0, alpha: -pi/2, d: 0.1, theta: 0}
  - {type: prismatic, a: 0, alpha: -pi/2, d: 0.1, theta: -pi/2}
  - {type: prismatic, a: 0, alpha: 0, d: 0.2, theta: 0}
  - {type: revolute, a: 0, alpha: -pi/2, d: 0}
  - {type: revolute, a: 0, alpha: pi/2, d: 0}
  - {type: revolute, a: 0, alpha: 0, d: 0.1}
