name: kr5
joints:
  - {a: 0.18, alpha: pi/2, d: 0.4}
  - {a: 0.6, alpha: pi, d: 0}
  - {a: 0.12, alpha: -pi/2, d: 0}
  - {a: 0, alpha: pi/2, d: -0.62}
  - {a: 0, alpha: pi/2, d: 0}
  - {a: 0, alpha: pi, d: -0.115}
