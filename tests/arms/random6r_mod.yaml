# A random 6R arm, modified DH, arbitrary twists and theta offsets (the general path)
name: random6r_mod
convention: modified
joints:
  - {a: 0.5540, alpha: 1.4124, d: 0.0495, theta: -1.4018}
  - {a: -0.4072, alpha: 2.9526, d: 0.0193, theta: -2.4136}
  - {a: 0.1482, alpha: 1.7385, d: 0.1356, theta: 2.6220}
  - {a: -0.5525, alpha: 0.1796, d: -0.0488, theta: -2.7498}
  - {a: 0.1696, alpha: 2.2157, d: 0.1115, theta: -1.5074}
  - {a: 0.4079, alpha: 0.0597, d: 0.0131, theta: 1.5898}
