# fuzz_dh.py family h: catalogue arm xarm7 (approximate published DH)
name: h_xarm7
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.267, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0525, alpha: pi/2, d: 0.293, theta: 0.0}
  - {type: revolute, a: 0.0775, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.3425, theta: 0.0}
  - {type: revolute, a: 0.076, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0.0, d: 0.097, theta: 0.0}
task: pose
