# fuzz_dh.py family g: limits narrower than a turn, off-centre
name: g_narrow_lim_15_seed2
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0, limits: [0.619, 1.721]}
  - {type: revolute, a: 0.4137, alpha: 0, d: 0.0, theta: 0.0, limits: [-1.966, 0.192]}
  - {type: revolute, a: -0.0261, alpha: -pi/2, d: 0.0, theta: 0.0, limits: [-0.337, 1.791]}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.3037, theta: 0.0, limits: [-3.06, -0.208]}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0, limits: [-2.152, 0.154]}
  - {type: revolute, a: 0.0, alpha: 0, d: -0.1303, theta: 0.0, limits: [0.903, 1.995]}
task: pose
