# A KUKA LWR 4-like 7R arm (standard DH, lengths in m, no joint limits): the iiwa's layout with the twists
# of the other sign and a forearm 1 cm shorter than the upper arm, so that the folded elbow (q4 = pi) puts the
# wrist centre 1 cm from the shoulder, on the inner boundary of the reach.
name: lwr4_like
convention: standard
joints:
  - {a: 0, alpha: pi/2,  d: 0.31}
  - {a: 0, alpha: -pi/2, d: 0}
  - {a: 0, alpha: -pi/2, d: 0.4}
  - {a: 0, alpha: pi/2,  d: 0}
  - {a: 0, alpha: pi/2,  d: 0.39}
  - {a: 0, alpha: -pi/2, d: 0}
  - {a: 0, alpha: 0,     d: 0.078}
