# Kinova Gen3 lite as ssik 8.2's prebuilt gen3_lite_ik module models it (its DH table and base/tool frames, from
# Kinova's URDF, whose twists are written 1.5708: axes 2 and 3 are nearly parallel, hence d2, d3 = -38 km). The general
# 6R path. At the structured poses of tests/test_c_general.py's fallback test (a reach boundary and a wrist
# singularity at once) the kernel finds no root and Newton converged only from the 11th to 40th start.
name: gen3_lite_urdf_dh
convention: standard
joints:
  - {type: revolute, a: 0, alpha: 1.5708, d: 0.11500011019615311, theta: 0, limits: [-2.69, 2.69]}
  - {type: revolute, a: 0, alpha: 3.1415853071795867, d: -38113.82317678443, theta: 0, limits: [-2.69, 2.69]}
  - {type: revolute, a: 0, alpha: 1.5708, d: -38113.833177298686, theta: 0, limits: [-2.69, 2.69]}
  - {type: revolute, a: 0.00000000000000000000008862734801432881, alpha: 1.5708, d: 0.24500010468728992, theta: 1.5707963267948966, limits: [-2.59, 2.59]}
  - {type: revolute, a: 0.00000000000000000000000000007573985294317078, alpha: 1.5708, d: 0.05700038568672811, theta: 3.141592653589793, limits: [-2.57, 2.57]}
  - {type: revolute, a: -0.00000000000000000000003798313291924919, alpha: 0, d: 0.10500000000070828, theta: 0, limits: [-2.59, 2.59]}
base: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.12825], [0, 0, 0, 1]]
tool: [[-3.067080298616487e-44, -0.9999999999999999, 0, 0], [0.9999999999999997, -7.631646594434302e-45, 0, 0], [1.2354470117538674e-22, 1.235447011753868e-22, 0.9999999999999996, 0], [0, 0, 0, 1]]
