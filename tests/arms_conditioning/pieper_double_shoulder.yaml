# A random Pieper table (benchmarks/fuzz_dh.py gen --seed 2027, a_pieper_sta_00). At q = (pi, pi/2, pi/2, 0, pi, 0)
# the shoulder's two-root step is a double root whose discriminant rounds to 1.3e-14 of its radius (0.06), so its
# roots come out 1.1e-7 rad apart and the wrist 1.1e-7 from its singular case: valid solutions next to the
# configuration's wrist family, not it. `ikgen generate` refused the arm for that (round-angle 49/50).
name: pieper_double_shoulder
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: -0.438, alpha: pi/2, d: 0.0994, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: -0.4981, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.0562, theta: 0.0}
task: pose
tool: [[-0.571768256610054, 0.75617816991878, -0.318238332184205, 0.0447], [-0.062368980352963, 0.346713443046972, 0.935895239169559, -0.0721], [0.818041057052048, 0.554963389557185, -0.151077679451233, 0.0983], [0.0, 0.0, 0.0, 1.0]]
