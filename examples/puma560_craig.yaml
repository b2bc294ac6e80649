# PUMA 560 in modified (Craig) DH, Craig's "Introduction to Robotics", Fig 3.21 / Table 3.x.
# Each row is: alpha_{i-1}, a_{i-1}, d_i, theta_i, so A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d).
name: puma560_craig
convention: modified
angle_unit: deg
parameters: {a2: 0.4318, a3: 0.0203, d3: 0.15005, d4: 0.4318}
joints:
  - {type: revolute, alpha: 0,   a: 0,  d: 0,  theta: 0}
  - {type: revolute, alpha: -90, a: 0,  d: 0,  theta: 0}
  - {type: revolute, alpha: 0,   a: a2, d: d3, theta: 0}
  - {type: revolute, alpha: -90, a: a3, d: d4, theta: 0}
  - {type: revolute, alpha: 90,  a: 0,  d: 0,  theta: 0}
  - {type: revolute, alpha: -90, a: 0,  d: 0,  theta: 0}
