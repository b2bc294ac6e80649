# Seed chapter, section 3.4.2: the spherical wrist as ZYZ Euler angles, R = Rz(theta4) Ry(theta5) Rz(theta6)
# (the DH twists -90 and 90 deg turn the middle axis into y). The target is the orientation only.
# Case I (r33 != +-1): two solutions, theta5 from r33 = c5 with either sign of s5. Case II (r33 = +-1):
# only theta4 + theta6 (or theta4 - theta6) is fixed; the solver holds one angle and reports the family.
name: zyz_wrist
convention: standard
task: rotation
angle_unit: deg
joints:
  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0}
  - {type: revolute, a: 0, alpha: 90,  d: 0, theta: 0}
  - {type: revolute, a: 0, alpha: 0,   d: 0, theta: 0}
