# ArmRobo as defined in IKBT's robot list (issue 15 there; modified DH, last joint prismatic)
name: armrobo
convention: modified
joints:
  - {a: 0, alpha: pi/2, d: 0.251}
  - {a: 0.19681, alpha: 0, d: 0}
  - {a: 0, alpha: pi/2, d: 0}
  - {a: 0, alpha: -pi/2, d: 0.145423}
  - {a: 0, alpha: pi/2, d: 0}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0}
