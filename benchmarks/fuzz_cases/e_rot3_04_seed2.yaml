# fuzz_dh.py family e: 3R wrist, rotation
name: e_rot3_04_seed2
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.0348, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.1081, theta: 0.0}
task: rotation
