name: abb_mod
convention: modified
angle_unit: deg
joints:
  - {alpha: 0, a: 0, d: 0.29, limits: [-165, 165]}
  - {alpha: -90, a: 0, d: 0, theta: -90, limits: [-110, 110]}
  - {alpha: 0, a: 0.27, d: 0, limits: [-110, 70]}
  - {alpha: -90, a: 0.07, d: 0.302, limits: [-160, 160]}
  - {alpha: 90, a: 0, d: 0, limits: [-120, 120]}
  - {alpha: -90, a: 0, d: 0.072, theta: 180, limits: [-400, 400]}
