# A 5-joint arm: the PUMA 560 without its last joint, with a 10 cm tool along the flange z axis. The
# target is the tool position and the direction of its z axis (IKFast's TranslationDirection5D): the
# rotation about the tool axis is free. The derivation finds the wrist centre p - 0.1 u, then the arm
# (four solutions) and the two wrist joints (two each): eight solutions.
name: puma5_direction
convention: standard
task: position+direction
parameters: {a2: 0.4318, a3: 0.0203, d3: 0.15005, d4: 0.4318}
joints:
  - {type: revolute, a: 0,  alpha: pi/2,  d: 0,  theta: 0}
  - {type: revolute, a: a2, alpha: 0,     d: 0,  theta: 0}
  - {type: revolute, a: a3, alpha: -pi/2, d: d3, theta: 0}
  - {type: revolute, a: 0,  alpha: pi/2,  d: d4, theta: 0}
  - {type: revolute, a: 0,  alpha: -pi/2, d: 0,  theta: 0}
tool: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]]
