# A spatial elbow arm with a shoulder offset (the seed's practice question 3), from the wrist position:
# left/right arm and elbow up/down, four solutions.
name: rrr_position_offset
task: position
parameters: {d1: 0.5, a2: 0.45, a3: 0.4, d: 0.15}
joints:
  - {type: revolute, a: 0,  alpha: pi/2, d: d1, theta: 0}
  - {type: revolute, a: a2, alpha: 0,    d: d,  theta: 0}
  - {type: revolute, a: a3, alpha: 0,    d: 0,  theta: 0}
