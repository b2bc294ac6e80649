# A spatial 3R with random twists for a position task (fuzz_dh.py seed 2030, e_pos3r_rand_01) whose tool point lies on
# axis 3 (a3 = 0, the point at d3 along it): q3 moves nothing the task reads, and the task Jacobian has rank 2 < 3.
name: pos3r_tool_on_axis3
convention: standard
joints:
  - {type: revolute, a: 0.0, alpha: -1.4087, d: 0.3095, theta: 0.0}
  - {type: revolute, a: -0.1074, alpha: 1.7339, d: -0.3429, theta: 0.0}
  - {type: revolute, a: 0.0, alpha: -pi/2, d: 0.3424, theta: 0.0}
task: position
