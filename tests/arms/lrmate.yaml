name: lrmate
angle_unit: deg
joints:
  - {a: 0.05, alpha: -90, d: 0.33}
  - {a: 0.33, alpha: 180, d: 0, theta: -90}
  - {a: 0.035, alpha: -90, d: 0, theta: 180}
  - {a: 0, alpha: 90, d: -0.335}
  - {a: 0, alpha: -90, d: 0}
  - {a: 0, alpha: 180, d: -0.08}
