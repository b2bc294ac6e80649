# A Pieper 6R (modified DH) whose positioning part has a skew axis and whose spherical wrist is not orthogonal
# (twists 1.856, 0.849): the quartic pattern. From a seeded random-table sweep (benchmarks/fuzz_dh.py family a).
# Kept out of tests/arms (whose arms every backend test compares to 1e-9): at its exactly singular round-angle
# configurations the wrist is ill-conditioned, and the JavaScript and Python differ there by ~1e-8 (libm rounding).
name: pieper_skew_wrist
convention: modified
joints:
  - {type: revolute, a: 0.0, alpha: 0, d: 0.1122, theta: 0.0}
  - {type: revolute, a: -0.1006, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.4827, alpha: pi/2, d: 0.1401, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -1.856, d: 0.5788, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0.849, d: 0.0, theta: 0.0}
task: pose
