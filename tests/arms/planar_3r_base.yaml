# A planar 3R arm in modified DH with a base frame turned about z and a tool along the last link:
# the planar task (x, y, phi).
name: planar_3r_base
convention: modified
task: planar
joints:
  - {type: revolute, a: 0,   alpha: 0, d: 0.1, theta: 0}
  - {type: revolute, a: 0.6, alpha: 0, d: 0,   theta: pi/6}
  - {type: revolute, a: 0.5, alpha: 0, d: 0,   theta: 0}
base: [[0, -1, 0, 0.2], [1, 0, 0, -0.1], [0, 0, 1, 0.3], [0, 0, 0, 1]]
tool: [[1, 0, 0, 0.25], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
