# Universal Robots UR10 (standard DH from the manufacturer's published table): an arm the examples
# and the tests do not hold, for the benchmark.
name: ur10
convention: standard
parameters: {d1: 0.1273, a2: -0.612, a3: -0.5723, d4: 0.163941, d5: 0.1157, d6: 0.0922}
joints:
  - {type: revolute, a: 0,  alpha: pi/2,  d: d1, theta: 0}
  - {type: revolute, a: a2, alpha: 0,     d: 0,  theta: 0}
  - {type: revolute, a: a3, alpha: 0,     d: 0,  theta: 0}
  - {type: revolute, a: 0,  alpha: pi/2,  d: d4, theta: 0}
  - {type: revolute, a: 0,  alpha: -pi/2, d: d5, theta: 0}
  - {type: revolute, a: 0,  alpha: 0,     d: d6, theta: 0}
