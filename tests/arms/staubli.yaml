name: staubli_tx90
parameters: {a2: 0.425, d3: 0.05, d4: 0.425, d6: 0.1}
joints:
  - {a: 0.05, alpha: -pi/2, d: 0}
  - {a: a2, alpha: 0, d: 0, theta: -pi/2}
  - {a: 0, alpha: pi/2, d: d3, theta: pi/2}
  - {a: 0, alpha: -pi/2, d: d4}
  - {a: 0, alpha: pi/2, d: 0}
  - {a: 0, alpha: 0, d: d6}
