# fuzz_dh.py family h: catalogue arm lite6 (approximate published DH)
name: h_lite6
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.2435, theta: 0.0}
  - {type: revolute, a: 0.2002, alpha: pi, d: 0.0, theta: -pi/2}
  - {type: revolute, a: 0.087, alpha: pi/2, d: 0.0, theta: -pi/2}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.2276, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0.0, d: 0.0615, theta: 0.0}
task: pose
