# Franka Emika Panda (modified DH from Franka's documentation), the flange 0.107 m after joint 7.
# Seven joints for a pose: q7 is the free joint (the only choice with a closed form); with q7 given, the
# shoulder (joints 1-3) is spherical: the distance from it to the wrist point gives q4, the wrist point
# seen from the flange gives q5, q6, and the shoulder q1, q2, q3: 8 solutions per value of q7.
name: panda
convention: modified
parameters: {d1: 0.333, d3: 0.316, a3: 0.0825, a4: -0.0825, d5: 0.384, a6: 0.088}
free: [7]
joints:
  - {a: 0,  alpha: 0,     d: d1, theta: 0, limits: [-2.8973, 2.8973]}
  - {a: 0,  alpha: -pi/2, d: 0,  theta: 0, limits: [-1.7628, 1.7628]}
  - {a: 0,  alpha: pi/2,  d: d3, theta: 0, limits: [-2.8973, 2.8973]}
  - {a: a3, alpha: pi/2,  d: 0,  theta: 0, limits: [-3.0718, -0.0698]}
  - {a: a4, alpha: -pi/2, d: d5, theta: 0, limits: [-2.8973, 2.8973]}
  - {a: 0,  alpha: pi/2,  d: 0,  theta: 0, limits: [-0.0175, 3.7525]}
  - {a: a6, alpha: pi/2,  d: 0,  theta: 0, limits: [-2.8973, 2.8973]}
tool: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.107], [0, 0, 0, 1]]
