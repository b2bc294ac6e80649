name: irb140
parameters: {a1: 0.07, d1: 0.352, a2: 0.36, d4: 0.38, d6: 0.065}
joints:
  - {a: a1, alpha: -pi/2, d: d1}
  - {a: a2, alpha: 0, d: 0, theta: -pi/2}
  - {a: 0, alpha: pi/2, d: 0, theta: pi}
  - {a: 0, alpha: -pi/2, d: d4}
  - {a: 0, alpha: pi/2, d: 0}
  - {a: 0, alpha: 0, d: d6, theta: pi}
