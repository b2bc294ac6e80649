name: twelve
joints:
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
