# Kinova Mico (m1n6s200), classic DH from Kinova's DH document: D1 0.2755, D2 0.29, D3 0.1233,
# D4 = D5 = 0.0741, D6 0.16, e2 0.007, wrist angle 60 deg (d4b = D3 + sa/s2a D4, ...)
name: mico
joints:
  - {a: 0, alpha: pi/2, d: 0.2755}
  - {a: 0.29, alpha: pi, d: 0}
  - {a: 0, alpha: pi/2, d: -0.007}
  - {a: 0, alpha: pi/3, d: -0.16608}
  - {a: 0, alpha: pi/3, d: -0.08556}
  - {a: 0, alpha: pi, d: -0.20278}
