# A Rizon-4-like 7R arm (standard DH, lengths in m): the z-y-z-y-z-y-z layout of a torque-controlled
# 7-DOF arm with small offsets at every joint, so that no three consecutive axes meet; holding any one
# joint leaves a general 6R without closed form (the general path with the free joint as an input).
name: rizon_like
joints:
  - {a: 0.0,    alpha: pi/2,  d: 0.365,  limits: [-2.79, 2.79]}
  - {a: 0.030,  alpha: -pi/2, d: 0.035,  limits: [-2.27, 2.27]}
  - {a: 0.035,  alpha: pi/2,  d: 0.395,  limits: [-2.97, 2.97]}
  - {a: -0.020, alpha: -pi/2, d: -0.025, limits: [-1.87, 2.68]}
  - {a: -0.020, alpha: pi/2,  d: 0.385,  limits: [-2.97, 2.97]}
  - {a: 0.025,  alpha: -pi/2, d: 0.030,  limits: [-1.40, 4.45]}
  - {a: 0.0,    alpha: 0,     d: 0.110,  limits: [-2.97, 2.97]}
