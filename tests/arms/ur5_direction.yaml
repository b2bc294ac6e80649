# A UR5 without its last joint: the tool position and the direction of the flange z axis (5 joints).
name: ur5_direction
task: position+direction
parameters: {d1: 0.089159, a2: -0.425, a3: -0.39225, d4: 0.10915, d5: 0.09465}
joints:
  - {type: revolute, a: 0,  alpha: pi/2,  d: d1, theta: 0}
  - {type: revolute, a: a2, alpha: 0,     d: 0,  theta: 0}
  - {type: revolute, a: a3, alpha: 0,     d: 0,  theta: 0}
  - {type: revolute, a: 0,  alpha: pi/2,  d: d4, theta: 0}
  - {type: revolute, a: 0,  alpha: -pi/2, d: d5, theta: 0}
tool: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.0823], [0, 0, 0, 1]]
