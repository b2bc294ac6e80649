name: coaxial
convention: standard
joints:
  - {a: 0, alpha: 0, d: 0, theta: pi/2}
  - {a: 0.455, alpha: -pi/2, d: 0, theta: 0}
  - {a: 0.067, alpha: 0, d: 0.328, theta: 0}
  - {a: 0, alpha: pi/2, d: 0.436, theta: pi}
  - {a: 0, alpha: pi/2, d: 0, theta: pi}
  - {a: 0, alpha: -pi/2, d: 0, theta: 0}
