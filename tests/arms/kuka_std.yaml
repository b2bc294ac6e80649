name: kuka_std
angle_unit: deg
parameters: {a1: 0.025, a2: 0.315, a3: 0.035, d1: 0.4, d4: 0.365, d6: 0.08}
joints:
  - {a: a1, alpha: -90, d: d1, limits: [-170, 170]}
  - {a: a2, alpha: 0, d: 0, theta: -90, limits: [-190, 45]}
  - {a: a3, alpha: 90, d: 0, theta: 90, limits: [-120, 156]}
  - {a: 0, alpha: -90, d: d4, limits: [-185, 185]}
  - {a: 0, alpha: 90, d: 0, limits: [-120, 120]}
  - {a: 0, alpha: 0, d: d6, limits: [-350, 350]}
