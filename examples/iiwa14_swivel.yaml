# KUKA LBR iiwa 14 R820 with the arm angle as its free input (free: swivel): the iiwa is an SRS arm (the axes
# of q1, q2, q3 meet at the shoulder, those of q5, q6, q7 at the wrist), so the pose fixes the wrist point and
# the elbow q4; the rest of the self-motion is the turn of the elbow about the shoulder-wrist line. solve(T, free=[psi])
# gives the 8 solutions at arm angle psi; free_values(q) is the arm angle of a configuration.
name: iiwa14_swivel
convention: standard
parameters: {d1: 0.36, d3: 0.42, d5: 0.4, d7: 0.126}
free: swivel
joints:
  - {a: 0, alpha: -pi/2, d: d1, theta: 0, limits: [-2.967, 2.967]}
  - {a: 0, alpha: pi/2,  d: 0,  theta: 0, limits: [-2.094, 2.094]}
  - {a: 0, alpha: pi/2,  d: d3, theta: 0, limits: [-2.967, 2.967]}
  - {a: 0, alpha: -pi/2, d: 0,  theta: 0, limits: [-2.094, 2.094]}
  - {a: 0, alpha: -pi/2, d: d5, theta: 0, limits: [-2.967, 2.967]}
  - {a: 0, alpha: pi/2,  d: 0,  theta: 0, limits: [-2.094, 2.094]}
  - {a: 0, alpha: 0,     d: d7, theta: 0, limits: [-3.054, 3.054]}
