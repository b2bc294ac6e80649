# fuzz_dh.py family g: zero lengths everywhere but a2, d4 (flange at wrist centre)
name: g_zero_len_00
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.4, alpha: 0, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.4, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.0, theta: 0.0}
task: pose
