# fuzz_dh.py family h: catalogue arm sawyer (approximate published DH)
name: h_sawyer
convention: standard
joints:
  - {type: revolute, a: 0.081, alpha: -pi/2, d: 0.317, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.1925, theta: -pi/2}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.4, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: -0.1685, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.4, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.1363, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0.0, d: 0.13375, theta: 0.0}
task: pose
