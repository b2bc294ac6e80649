name: random_wrist_6
convention: standard
joints:
  - {a: 0, alpha: -pi/2, d: 0, theta: -pi/2}
  - {a: 0.419, alpha: pi/2, d: 0, theta: pi}
  - {a: 0.174, alpha: pi/2, d: 0.355, theta: pi/2}
  - {a: 0, alpha: pi/2, d: 0.397, theta: pi/2}
  - {a: 0, alpha: pi/2, d: 0, theta: 0}
  - {a: 0, alpha: -pi/2, d: 0.181, theta: pi}
