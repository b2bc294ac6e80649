# Seed chapter, section 3.1 / Fig 3.1: the 2-link planar arm, with symbolic link lengths.
# a1 and a2 have no values: they become keyword arguments of the generated solve()/fk().
name: planar_2r
convention: standard
parameters:
  a1: null
  a2: null
joints:
  - {type: revolute, a: a1, alpha: 0, d: 0, theta: 0}
  - {type: revolute, a: a2, alpha: 0, d: 0, theta: 0}
