# A random 6R arm, standard DH, arbitrary twists and theta offsets (the general path)
name: random6r_std
convention: standard
joints:
  - {a: 0.31, alpha: 0.7, d: 0.12, theta: 0.1}
  - {a: 0.52, alpha: -1.1, d: 0.21, theta: -0.4}
  - {a: 0.17, alpha: 0.4, d: -0.33, theta: 0.8}
  - {a: 0.41, alpha: 2.1, d: 0.27, theta: 0.3}
  - {a: 0.23, alpha: -0.6, d: 0.15, theta: -1.2}
  - {a: 0.11, alpha: 1.3, d: 0.09, theta: 0.5}
