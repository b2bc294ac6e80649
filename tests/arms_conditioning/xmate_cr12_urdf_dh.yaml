# Rokae xMate CR12: the standard DH table `ikgen dh` writes of the URDF chain world -> xMateCR12_link6 (exact, not
# snapped) of RokaeRobot/rokae_ros2 @ d6a508c, rokae_description/urdf/xMateCR12.urdf.xacro expanded with xacro 2.1.1
# (Apache-2.0). A CRX-like offset wrist: the general 6R path, whose determinant is a perfect square g^2 at every pose
# (two solutions at each root of g). Near its singular wrist (q5 within two degrees of pi) two roots of g lie
# milliradians apart, with a cluster of eight roots of det M around them: see tests/test_c_general.py's twin test.
name: xmate_cr12_urdf_dh
convention: standard
joints:
  - {type: revolute, a: 0, alpha: -pi/2, d: 0.35, theta: 0, limits: [-6.2832, 6.2832]}  # q1: joint1
  - {type: revolute, a: 0.76, alpha: pi, d: 0, theta: -pi/2, limits: [-2.9671, 2.9671]}  # q2: joint2
  - {type: revolute, a: 0, alpha: pi/2, d: 0, theta: pi/2, limits: [-6.2832, 6.2832]}  # q3: joint3
  - {type: revolute, a: 0, alpha: -pi/2, d: 0.54, theta: 0, limits: [-6.2832, 6.2832]}  # q4: joint4
  - {type: revolute, a: 0, alpha: pi/2, d: 0.15, theta: 0, limits: [-6.2832, 6.2832]}  # q5: joint5
  - {type: revolute, a: 0, alpha: 0, d: 0.127, theta: pi, limits: [-6.2832, 6.2832]}  # q6: joint6
