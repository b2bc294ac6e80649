name: puma_sym
parameters: {a2: null, a3: null, d3: null, d4: null}
joints:
  - {a: 0, alpha: pi/2}
  - {a: a2, alpha: 0}
  - {a: a3, alpha: -pi/2, d: d3}
  - {a: 0, alpha: pi/2, d: d4}
  - {a: 0, alpha: -pi/2}
  - {a: 0, alpha: 0}
