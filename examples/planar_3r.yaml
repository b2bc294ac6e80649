# Seed chapter, practice question 1: the 3-link planar arm from the end-effector position (x, y) and
# its orientation gamma = theta1 + theta2 + theta3 (the angle of the tool x axis about the base z axis):
# the planar task (x, y, phi), two solutions (elbow down and elbow up).
name: planar_3r
convention: standard
task: planar
parameters: {a1: 0.5, a2: 0.4, a3: 0.2}
joints:
  - {type: revolute, a: a1, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: a2, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: a3, alpha: 0, d: 0, theta: 0}
