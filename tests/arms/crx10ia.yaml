# Fanuc CRX-10iA-like collaborative arm (approximate: 540 mm upper arm, 540 mm forearm, 150 mm
# shoulder/elbow offsets, 160 mm wrist offsets; cuspidal, not Pieper)
name: crx10ia
convention: modified
joints:
  - {a: 0, alpha: 0, d: 0}
  - {a: 0, alpha: -pi/2, d: 0, theta: -pi/2}
  - {a: 0.540, alpha: pi, d: 0}
  - {a: 0, alpha: -pi/2, d: -0.540}
  - {a: 0, alpha: pi/2, d: 0.150}
  - {a: 0, alpha: -pi/2, d: -0.160}
