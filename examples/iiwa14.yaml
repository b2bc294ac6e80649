# KUKA LBR iiwa 14 R820 (standard DH from the manufacturer's data: d1 = 0.36, d3 = 0.42, d5 = 0.4, d7 = 0.126,
# the flange). Seven joints for a pose: one joint is free. Without `free:` ikgen tries every choice and keeps
# the cheapest closed form (q3, the elbow's upper neighbour: 8 solutions per value of q3).
name: iiwa14
convention: standard
parameters: {d1: 0.36, d3: 0.42, d5: 0.4, d7: 0.126}
joints:
  - {a: 0, alpha: -pi/2, d: d1, theta: 0, limits: [-2.967, 2.967]}
  - {a: 0, alpha: pi/2,  d: 0,  theta: 0, limits: [-2.094, 2.094]}
  - {a: 0, alpha: pi/2,  d: d3, theta: 0, limits: [-2.967, 2.967]}
  - {a: 0, alpha: -pi/2, d: 0,  theta: 0, limits: [-2.094, 2.094]}
  - {a: 0, alpha: -pi/2, d: d5, theta: 0, limits: [-2.967, 2.967]}
  - {a: 0, alpha: pi/2,  d: 0,  theta: 0, limits: [-2.094, 2.094]}
  - {a: 0, alpha: 0,     d: d7, theta: 0, limits: [-3.054, 3.054]}
