# A Kassow-KR810-like 7R arm (modified DH, lengths in m): a long upper arm and forearm and a wrist
# whose axes are offset from each other (no three consecutive axes meet); holding any one joint leaves
# a general 6R without closed form.
name: kassow_like
convention: modified
joints:
  - {a: 0,      alpha: 0,     d: 0.2075}
  - {a: 0,      alpha: -pi/2, d: 0.1400}
  - {a: 0.0350, alpha: pi/2,  d: 0.4000}
  - {a: 0.0300, alpha: -pi/2, d: -0.1200}
  - {a: 0.0250, alpha: pi/2,  d: 0.4000}
  - {a: 0.0800, alpha: -pi/2, d: 0.1100}
  - {a: 0.0600, alpha: pi/2,  d: 0.1050}
