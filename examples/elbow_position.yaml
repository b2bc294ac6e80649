# Seed chapter, section 3.4.1 (Fig 3.7): the inverse position of the elbow manipulator, the first three
# joints of the Fig 3.6 arm: the wrist point from theta1, theta2, theta3 (two shoulder solutions times
# elbow up/down: four solutions).
name: elbow_position
convention: standard
task: position
parameters: {d1: 0.4, a2: 0.5, a3: 0.4}
joints:
  - {type: revolute, a: 0,  alpha: pi/2, d: d1, theta: 0}
  - {type: revolute, a: a2, alpha: 0,    d: 0,  theta: 0}
  - {type: revolute, a: a3, alpha: 0,    d: 0,  theta: 0}
