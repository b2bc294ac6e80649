# A Pieper arm whose second twist is 1.6013 rad, not pi/2 (a calibrated or off-standard table; from the random-DH
# sweep, benchmarks/fuzz_dh.py seed 2050, a_pieper_sta_02). Its q3 step divides by sin(1.6013)^2, which the code
# printers wrote as x/(sin(1.6013))*(sin(1.6013)); c3, s3 came out scaled by sin(1.6013)^4 and 2.5 % of random
# poses lost their solutions.
name: skew_twist_pieper
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -1.6013, d: 0.1514, theta: 0.0}
  - {type: revolute, a: 0.4136, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: -0.2055, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.1717, theta: 0.0}
task: pose
