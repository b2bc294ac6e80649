# The seed's 2-link planar arm (Fig 3.1) with numeric lengths a1 > a2, solved from (x, y).
name: planar_2r_num
task: position
joints:
  - {type: revolute, a: 0.7, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: 0.45, alpha: 0, d: 0, theta: 0}
