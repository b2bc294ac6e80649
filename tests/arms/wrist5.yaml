name: wrist5
parameters: {d1: 0.3, a2: 0.4, d4: 0.35, d5: 0.08}
joints:
  - {a: 0, alpha: pi/2, d: d1}
  - {a: a2, alpha: 0, d: 0}
  - {a: 0, alpha: pi/2, d: 0, theta: pi/2}
  - {a: 0, alpha: -pi/2, d: d4}
  - {a: 0, alpha: 0, d: d5}
