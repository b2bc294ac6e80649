# Seed chapter, practice question 3: the Fig 3.6 arm with a shoulder offset d, which gives four
# inverse-position solutions (left/right arm x elbow up/down), times two wrist flips.
# The joint-3 axis frame is set so the upper arm and forearm are both along x, as in the chapter.
name: spherical_wrist_offset
convention: standard
angle_unit: deg
parameters: {d1: 0.4, a2: 0.5, a3: 0.4, d: 0.15, d6: 0.1}
joints:
  - {type: revolute, a: 0,  alpha: 90,  d: d1, theta: 0}
  - {type: revolute, a: a2, alpha: 0,   d: d,  theta: 0}
  - {type: revolute, a: 0,  alpha: 90,  d: 0,  theta: 90}
  - {type: revolute, a: 0,  alpha: -90, d: a3, theta: 0}
  - {type: revolute, a: 0,  alpha: 90,  d: 0,  theta: 0}
  - {type: revolute, a: 0,  alpha: 0,   d: d6, theta: 0}
