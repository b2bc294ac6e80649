# PUMA 560, standard DH as in Corke's Robotics Toolbox (shoulder offset d3: 8 solutions).
name: puma560
convention: standard
parameters: {a2: 0.4318, a3: 0.0203, d3: 0.15005, d4: 0.4318}
joints:
  - {type: revolute, a: 0,  alpha: pi/2,  d: 0,  theta: 0, limits: [-2.7925, 2.7925]}
  - {type: revolute, a: a2, alpha: 0,     d: 0,  theta: 0, limits: [-3.9270, 0.7854]}
  - {type: revolute, a: a3, alpha: -pi/2, d: d3, theta: 0, limits: [-0.7854, 3.9270]}
  - {type: revolute, a: 0,  alpha: pi/2,  d: d4, theta: 0, limits: [-1.9199, 2.9671]}
  - {type: revolute, a: 0,  alpha: -pi/2, d: 0,  theta: 0, limits: [-1.7453, 1.7453]}
  - {type: revolute, a: 0,  alpha: 0,     d: 0,  theta: 0, limits: [-4.6426, 4.6426]}
