# fuzz_dh.py family a: Pieper 6R with a spherical wrist
name: a_pieper_mod_09_seed2
convention: modified
joints:
  - {type: revolute, a: 0.0, alpha: 0, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.4108, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0777, alpha: pi/2, d: -0.3756, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.043, theta: 0.0}
task: pose
