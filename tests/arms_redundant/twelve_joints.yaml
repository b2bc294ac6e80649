# Twelve joints without structure (alpha = pi/2, a = d = 0.1): 924 choices of six free joints, none with a
# closed form (from benchmarks/fuzz_dh.py)
name: twelve
joints:
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
  - {a: 0.1, alpha: pi/2, d: 0.1, theta: 0}
