# fuzz_dh.py family b: UR-like: axes 2, 3, 4 parallel
name: b_ur_mod_05
convention: modified
joints:
  - {type: revolute, a: 0.0, alpha: 0, d: 0.125, theta: 0.0}
  - {type: revolute, a: -0.091, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.4585, alpha: 0, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.2867, alpha: 0, d: 0.1102, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0755, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: -0.0638, theta: 0.0}
task: pose
