# fuzz_dh.py family h: catalogue arm gofa (approximate published DH)
name: h_gofa
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.265, theta: 0.0}
  - {type: revolute, a: 0.444, alpha: 0.0, d: 0.0, theta: -pi/2}
  - {type: revolute, a: 0.11, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.47, theta: 0.0}
  - {type: revolute, a: 0.08, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0.0, d: 0.101, theta: 0.0}
task: pose
