# Seed chapter, section 3.1 / Fig 3.1: the 2-link planar arm solved from the tool position (x, y),
# with both elbows (elbow down and elbow up). The link lengths are symbolic: a1 and a2 have no values,
# so they become keyword arguments of the generated solve()/fk(), e.g. solve((x, y), a1=0.5, a2=0.3).
name: planar_2r
convention: standard
task: position
parameters:
  a1: null
  a2: null
joints:
  - {type: revolute, a: a1, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: a2, alpha: 0, d: 0, theta: 0}
