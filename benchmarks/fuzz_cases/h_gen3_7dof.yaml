# fuzz_dh.py family h: catalogue arm gen3_7dof (approximate published DH)
name: h_gen3_7dof
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.2848, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.0118, theta: pi}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.4208, theta: pi}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.0128, theta: pi}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.3143, theta: pi}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: pi}
  - {type: revolute, a: 0.0, alpha: pi, d: -0.1674, theta: pi}
task: pose
