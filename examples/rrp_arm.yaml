# Seed chapter, practice question 2: the RRP (spherical) arm. Joint 1 turns about the vertical,
# joint 2 raises the arm, joint 3 extends it. The base height is a1 and the fixed arm segments
# a2 + a3 sit in the prismatic offset, so q3 = d3 of the chapter's answer.
name: rrp_arm
convention: standard
angle_unit: deg
parameters: {a1: 0.3, a2: 0.1, a3: 0.05}
joints:
  - {type: revolute,  a: 0, alpha: 90, d: a1, theta: 0}
  - {type: revolute,  a: 0, alpha: 90, d: 0,  theta: 90}
  - {type: prismatic, a: 0, alpha: 0,  d: a2 + a3, theta: 0, limits: [0, 1.0]}
