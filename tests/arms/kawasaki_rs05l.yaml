# Kawasaki RS05L as defined in IKBT's robot list (uw-biorobotics/IKBT, modified DH, lengths in m)
name: kawasaki_rs05l
convention: modified
joints:
  - {a: 0, alpha: 0, d: 0}
  - {a: 0.105, alpha: pi/2, d: 0}
  - {a: 0.330, alpha: 0, d: 0}
  - {a: 0.080, alpha: -pi/2, d: 0}
  - {a: 0, alpha: -pi/2, d: 0.410}
  - {a: 0, alpha: pi/2, d: 0}
