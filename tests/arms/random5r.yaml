# A general 5R arm (arbitrary twists): the pattern search finds nothing, and the general
# elimination path is for six joints: refused with exit 3
name: random5r
joints:
  - {a: 0.31, alpha: 0.7, d: 0.12, theta: 0.1}
  - {a: 0.52, alpha: -1.1, d: 0.21, theta: -0.4}
  - {a: 0.17, alpha: 0.4, d: -0.33, theta: 0.8}
  - {a: 0.41, alpha: 2.1, d: 0.27, theta: 0.3}
  - {a: 0.23, alpha: -0.6, d: 0.15, theta: -1.2}
