# SRS with an elbow offset (a3, a4 nonzero: the elbow is not on the upper-arm axis) and twisted shoulder
name: srs_offset
convention: standard
joints:
  - {a: 0, alpha: -pi/2, d: 0.3}
  - {a: 0, alpha: pi/2,  d: 0}
  - {a: 0.05, alpha: pi/2,  d: 0.35}
  - {a: -0.04, alpha: -pi/2, d: 0}
  - {a: 0, alpha: -pi/2, d: 0.3}
  - {a: 0, alpha: pi/2,  d: 0}
  - {a: 0, alpha: 0,     d: 0.1}
