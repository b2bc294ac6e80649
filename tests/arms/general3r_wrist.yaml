# A general 3-axis positioning arm (arbitrary twists and offsets) with a spherical wrist: the wrist-centre
# equations give a quartic (Pieper), found by the quartic pattern
name: general3r_wrist
joints:
  - {a: 0.15, alpha: 0.7, d: 0.40, theta: 0}
  - {a: 0.60, alpha: -1.1, d: 0.12, theta: 0}
  - {a: 0.10, alpha: 1.9, d: -0.08, theta: 0}
  - {a: 0, alpha: pi/2, d: 0.55, theta: 0}
  - {a: 0, alpha: -pi/2, d: 0, theta: 0}
  - {a: 0, alpha: 0, d: 0.10, theta: 0}
