# Seed chapter, practice question 1: the 3-link planar arm with the orientation
# gamma = theta1 + theta2 + theta3 of the end effector.
name: planar_3r
convention: standard
parameters: {a1: 0.5, a2: 0.4, a3: 0.2}
joints:
  - {type: revolute, a: a1, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: a2, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: a3, alpha: 0, d: 0, theta: 0}
