# fuzz_dh.py family h: catalogue arm meca500 (approximate published DH)
name: h_meca500
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.135, theta: 0.0}
  - {type: revolute, a: 0.135, alpha: 0.0, d: 0.0, theta: -pi/2}
  - {type: revolute, a: 0.038, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.12, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0.0, d: 0.07, theta: pi}
task: pose
