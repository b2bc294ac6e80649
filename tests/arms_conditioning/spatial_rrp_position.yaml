# A spatial RRP arm for its tool point (benchmarks/fuzz_dh.py gen --seed 2029, c_rrp3_01): the 64-degree twist makes
# the prismatic joint's value a root of a quartic, which no pattern takes, so it has no closed form in ikgen; its
# numeric solver was refused by `ikgen generate --numeric` (175 of its right solutions judged by the orientation).
name: spatial_rrp_position
convention: standard
joints:
  - {type: revolute, a: -0.1394, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0462, alpha: -1.1167, d: 0.1733, theta: 0.0}
  - {type: prismatic, a: 0.0, alpha: 0, d: 0.0, theta: 0.0, limits: [0.05, 1.0]}
task: position
