name: random_wrist_7
convention: modified
joints:
  - {a: 0.448, alpha: -pi/2, d: 0, theta: pi/2}
  - {a: 0, alpha: pi/2, d: 0.103, theta: pi}
  - {a: 0.276, alpha: -pi/2, d: 0.409, theta: 0}
  - {a: 0, alpha: pi/2, d: 0.237, theta: 0}
  - {a: 0, alpha: pi/2, d: 0, theta: pi/2}
  - {a: 0, alpha: pi/2, d: 0.127, theta: pi/2}
