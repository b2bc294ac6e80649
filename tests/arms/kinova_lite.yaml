# Kinova Gen3 lite as in IKBT's robot list ("KinovaLite", modified DH, lengths in m; d5 = 57 mm offset)
name: kinova_lite
convention: modified
joints:
  - {a: 0, alpha: 0, d: 0}
  - {a: 0, alpha: pi/2, d: 0}
  - {a: 0.280, alpha: 0, d: 0.010}
  - {a: 0, alpha: -pi/2, d: 0.245}
  - {a: 0, alpha: pi/2, d: 0.057}
  - {a: 0, alpha: -pi/2, d: 0.105}
