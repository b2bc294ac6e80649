name: lynx5
parameters: {d1: 0.07, a2: 0.146, a3: 0.187, d5: 0.1}
joints:
  - {a: 0, alpha: pi/2, d: d1}
  - {a: a2, alpha: 0, d: 0}
  - {a: a3, alpha: 0, d: 0}
  - {a: 0, alpha: pi/2, d: 0, theta: pi/2}
  - {a: 0, alpha: 0, d: d5}
