# fuzz_dh.py family d: general 6R, random twists
name: d_gen6r_sta_00_seed2
convention: standard
joints:
  - {type: revolute, a: 0.4443, alpha: 0.2953, d: -0.1484, theta: 0.0}
  - {type: revolute, a: -0.1301, alpha: 2.5758, d: 0.0209, theta: 0.0}
  - {type: revolute, a: -0.1056, alpha: -2.0641, d: -0.3483, theta: 0.0}
  - {type: revolute, a: -0.084, alpha: -0.2878, d: 0.3042, theta: 0.0}
  - {type: revolute, a: -0.3783, alpha: -0.2753, d: -0.367, theta: 0.0}
  - {type: revolute, a: -0.246, alpha: -0.0412, d: 0.3769, theta: 0.0}
task: pose
