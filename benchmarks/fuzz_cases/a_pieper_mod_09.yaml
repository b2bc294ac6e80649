# fuzz_dh.py family a: Pieper 6R with a spherical wrist
name: a_pieper_mod_09
convention: modified
joints:
  - {type: revolute, a: 0.0, alpha: 0, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.2981, alpha: pi/2, d: 0.4194, theta: 0.0}
  - {type: revolute, a: -0.0624, alpha: 1.1727, d: 0.0, theta: 0.0}
  - {type: revolute, a: -0.1954, alpha: pi/2, d: 0.2391, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
task: pose
