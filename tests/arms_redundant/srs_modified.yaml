# An SRS 7R in modified DH with a base and a tool frame, theta offsets and limits (the arm angle test arm)
name: srs_mod
convention: modified
base: [[0, -1, 0, 0.2], [1, 0, 0, -0.1], [0, 0, 1, 0.3], [0, 0, 0, 1]]
tool: [[0, 0, 1, 0.05], [0, 1, 0, 0.01], [-1, 0, 0, 0.12], [0, 0, 0, 1]]
joints:
  - {a: 0, alpha: 0,     d: 0.34, theta: 0.3, limits: [-2.9, 2.9]}
  - {a: 0, alpha: -pi/2, d: 0,    theta: pi/2, limits: [-2.0, 2.0]}
  - {a: 0, alpha: pi/2,  d: 0.4,  theta: 0, limits: [-2.9, 2.9]}
  - {a: 0, alpha: pi/2,  d: 0,    theta: -0.2, limits: [-2.0, 2.0]}
  - {a: 0, alpha: -pi/2, d: 0.39, theta: 0}
  - {a: 0, alpha: -pi/2, d: 0,    theta: 0}
  - {a: 0, alpha: pi/2,  d: 0.08, theta: 0.5}
