name: random_wrist_1
convention: standard
joints:
  - {a: 0, alpha: pi/2, d: 0.168, theta: -pi/2}
  - {a: 0.259, alpha: pi/2, d: 0, theta: -pi/2}
  - {a: 0, alpha: -pi/2, d: 0, theta: 0}
  - {a: 0, alpha: -pi/2, d: 0.211, theta: -pi/2}
  - {a: 0, alpha: pi/2, d: 0, theta: 0}
  - {a: 0, alpha: 0, d: 0.475, theta: 0}
