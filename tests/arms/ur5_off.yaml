name: ur5_off
joints:
  - {a: 0,  alpha: pi/2,  d: 0.089159, theta: pi}
  - {a: -0.425, alpha: 0, d: 0, theta: -pi/2}
  - {a: -0.39225, alpha: 0, d: 0}
  - {a: 0,  alpha: pi/2,  d: 0.10915, theta: -pi/2}
  - {a: 0,  alpha: -pi/2, d: 0.09465}
  - {a: 0,  alpha: 0,     d: 0.0823, theta: pi/4}
