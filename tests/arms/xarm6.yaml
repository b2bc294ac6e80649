# UFactory xArm6 (modified DH from the xArm user manual, lengths in m; offsets of joints 2, 3)
name: xarm6
convention: modified
joints:
  - {a: 0, alpha: 0, d: 0.267, theta: 0}
  - {a: 0, alpha: -pi/2, d: 0, theta: -1.3849179}
  - {a: 0.28948866, alpha: 0, d: 0, theta: 1.3849179}
  - {a: 0.0775, alpha: -pi/2, d: 0.3425, theta: 0}
  - {a: 0, alpha: pi/2, d: 0, theta: 0}
  - {a: 0.076, alpha: -pi/2, d: 0.097, theta: 0}
