# Seed chapter, Fig 3.6: 6-DOF elbow arm with a spherical wrist.
# The printed table has alpha5 = 0, which makes joints 5 and 6 parallel (no spherical wrist).
# A spherical wrist needs alpha4 = -90 deg and alpha5 = +90 deg, as in Spong's elbow manipulator;
# that is what this file uses. Lengths are chosen values. Note that the chapter writes Atan2(x, y)
# in Spong's argument order, i.e. atan2(y, x) in code.
name: spherical_wrist_6dof
convention: standard
angle_unit: deg
parameters: {d1: 0.4, a2: 0.5, a3: 0.4, d6: 0.1}
joints:
  - {type: revolute, a: 0,  alpha: 90,  d: d1, theta: 0}
  - {type: revolute, a: a2, alpha: 0,   d: 0,  theta: 0}
  - {type: revolute, a: a3, alpha: 0,   d: 0,  theta: 0}
  - {type: revolute, a: 0,  alpha: -90, d: 0,  theta: 0}
  - {type: revolute, a: 0,  alpha: 90,  d: 0,  theta: 0}
  - {type: revolute, a: 0,  alpha: 0,   d: d6, theta: 0}
