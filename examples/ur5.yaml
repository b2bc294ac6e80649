# Universal Robots UR5 (standard DH from the manufacturer): three parallel axes 2, 3, 4.
name: ur5
convention: standard
parameters: {d1: 0.089159, a2: -0.425, a3: -0.39225, d4: 0.10915, d5: 0.09465, d6: 0.0823}
joints:
  - {type: revolute, a: 0,  alpha: pi/2,  d: d1, theta: 0}
  - {type: revolute, a: a2, alpha: 0,     d: 0,  theta: 0}
  - {type: revolute, a: a3, alpha: 0,     d: 0,  theta: 0}
  - {type: revolute, a: 0,  alpha: pi/2,  d: d4, theta: 0}
  - {type: revolute, a: 0,  alpha: -pi/2, d: d5, theta: 0}
  - {type: revolute, a: 0,  alpha: 0,     d: d6, theta: 0}
