name: jaco
joints:
  - {a: 0, alpha: pi/2, d: 0.2755}
  - {a: 0.41, alpha: pi, d: 0}
  - {a: 0, alpha: pi/2, d: -0.0098}
  - {a: 0, alpha: 1.0472, d: -0.2502}
  - {a: 0, alpha: 1.0472, d: -0.0856}
  - {a: 0, alpha: pi, d: -0.2028}
