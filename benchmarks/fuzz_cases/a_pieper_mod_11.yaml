# fuzz_dh.py family a: Pieper 6R with a spherical wrist
name: a_pieper_mod_11
convention: modified
joints:
  - {type: revolute, a: 0.0, alpha: 0, d: 0.1122, theta: 0.0}
  - {type: revolute, a: -0.1006, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.4827, alpha: pi/2, d: 0.1401, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -1.856, d: 0.5788, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0.849, d: 0.0, theta: 0.0}
task: pose
