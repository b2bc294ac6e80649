name: tilted3r
angle_unit: deg
joints:
  - {a: 0.2, alpha: 60, d: 0.3}
  - {a: 0.4, alpha: 0, d: 0}
  - {a: 0.3, alpha: 0, d: 0.05}
