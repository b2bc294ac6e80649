# fuzz_dh.py family a: Pieper 6R with a spherical wrist
name: a_pieper_sta_08
convention: standard
joints:
  - {type: revolute, a: -0.2957, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.3828, alpha: -pi/2, d: 0.2082, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: pi/2, d: -0.2301, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.0, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: 0, d: 0.0551, theta: 0.0}
task: pose
tool: [[-0.348656020473631, -0.814932292301612, -0.462951766765751, -0.0732], [-0.540491951231682, -0.228718139950519, 0.809664413884755, -0.0908], [-0.765707143783614, 0.532516076209549, -0.360720388302527, -0.065], [0.0, 0.0, 0.0, 1.0]]
