# fuzz_dh.py family a: Pieper 6R with a spherical wrist
name: a_pieper_sta_02_seed2
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: 0.3042, d: 0.5438, theta: 0.0}
  - {type: revolute, a: -0.2618, alpha: 0, d: 0.274, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -2.2493, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.2398, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.1626, theta: 0.0}
task: pose
