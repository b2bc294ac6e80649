# A UR-like arm (axes 2, 3, 4 parallel) with a shoulder offset a1 and the wrist offsets of the opposite sign; from the
# random-DH sweep, benchmarks/fuzz_dh.py seed 2050, b_ur_sta_00. At q3 = 0 (the elbow straight) and s5 = 0 (the
# wrist singular) only the relaxed retry finds the pose's solution, and Newton converges to it only linearly.
name: ur_like_offsets
convention: standard
joints:
  - {type: revolute, a: 0.0578, alpha: -pi/2, d: 0.1832, theta: 0.0}
  - {type: revolute, a: 0.2005, alpha: 0, d: 0.1842, theta: 0.0}
  - {type: revolute, a: 0.5084, alpha: 0, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.0668, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: -0.0521, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.1977, theta: 0.0}
task: pose
