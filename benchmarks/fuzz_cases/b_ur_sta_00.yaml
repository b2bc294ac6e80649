# fuzz_dh.py family b: UR-like: axes 2, 3, 4 parallel
name: b_ur_sta_00
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.1561, theta: 0.0}
  - {type: revolute, a: -0.5867, alpha: 0, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.3542, alpha: 0, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.1099, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.1377, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.0, theta: 0.0}
task: pose
