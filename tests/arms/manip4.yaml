name: manip4
parameters: {d1: 0.077, a2: 0.13, a3: 0.124, a4: 0.126}
joints:
  - {a: 0, alpha: pi/2, d: d1}
  - {a: a2, alpha: 0, d: 0, theta: 1.385}
  - {a: a3, alpha: 0, d: 0, theta: -1.385}
  - {a: a4, alpha: 0, d: 0}
