name: elbow3r
parameters: {d1: 0.3, a2: 0.4, a3: 0.35}
joints:
  - {a: 0, alpha: pi/2, d: d1}
  - {a: a2, alpha: 0, d: 0}
  - {a: a3, alpha: 0, d: 0}
