<?xml version="1.0"?>
<!-- Kinematics of the Galaxea R1 (mobile base, torso and two 6R arms; the tests use the left arm): userguide-galaxea/URDF
     @ a915b30, R1/urdf/r1_v2_1_0.urdf; BSD (the package.xml of r1_v2_1_0).
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="r1_v2_1_0">
  <link name="base_link" />
  <link name="steer_motor_link1" />
  <joint name="steer_motor_joint1" type="revolute">
    <origin xyz="0.21516 0.28 0.12375" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="steer_motor_link1" />
    <axis xyz="0 0 1" />
    <limit lower="-1.5708" upper="1.5708" effort="44" velocity="3.1416" />
  </joint>
  <link name="wheel_motor_link1" />
  <joint name="wheel_motor_joint1" type="continuous">
    <origin xyz="0 0 -0.09525" rpy="0 0 0" />
    <parent link="steer_motor_link1" />
    <child link="wheel_motor_link1" />
    <axis xyz="0 1 0" />
  </joint>
  <link name="steer_motor_link2" />
  <joint name="steer_motor_joint2" type="revolute">
    <origin xyz="0.21516 -0.28 0.12375" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="steer_motor_link2" />
    <axis xyz="0 0 1" />
    <limit lower="-1.5708" upper="1.5708" effort="44" velocity="3.1416" />
  </joint>
  <link name="wheel_motor_link2" />
  <joint name="wheel_motor_joint2" type="continuous">
    <origin xyz="0 0 -0.09525" rpy="0 0 0" />
    <parent link="steer_motor_link2" />
    <child link="wheel_motor_link2" />
    <axis xyz="0 1 0" />
  </joint>
  <link name="steer_motor_link3" />
  <joint name="steer_motor_joint3" type="revolute">
    <origin xyz="-0.28084 0 0.12375" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="steer_motor_link3" />
    <axis xyz="0 0 1" />
    <limit lower="-1.5708" upper="1.5708" effort="44" velocity="3.1416" />
  </joint>
  <link name="wheel_motor_link3" />
  <joint name="wheel_motor_joint3" type="continuous">
    <origin xyz="0 0 -0.09525" rpy="0 0 0" />
    <parent link="steer_motor_link3" />
    <child link="wheel_motor_link3" />
    <axis xyz="0 1 0" />
  </joint>
  <link name="torso_link1" />
  <joint name="torso_joint1" type="revolute">
    <origin xyz="-0.032845 0 0.301" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="torso_link1" />
    <axis xyz="0 1 0" />
    <limit lower="-1.1345" upper="1.8326" effort="100" velocity="2.5" />
  </joint>
  <link name="torso_link2" />
  <joint name="torso_joint2" type="revolute">
    <origin xyz="0 0 0.4" rpy="0 0 0" />
    <parent link="torso_link1" />
    <child link="torso_link2" />
    <axis xyz="0 1 0" />
    <limit lower="-2.7925" upper="2.5307" effort="100" velocity="2.5" />
  </joint>
  <link name="torso_link3" />
  <joint name="torso_joint3" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0" />
    <parent link="torso_link2" />
    <child link="torso_link3" />
    <axis xyz="0 -1 0" />
    <limit lower="-1.8326" upper="1.5708" effort="100" velocity="2.5" />
  </joint>
  <link name="torso_link4" />
  <joint name="torso_joint4" type="revolute">
    <origin xyz="0 0 0.09962" rpy="0 0 0" />
    <parent link="torso_link3" />
    <child link="torso_link4" />
    <axis xyz="0 0 1" />
    <limit lower="-3.0543" upper="3.0543" effort="100" velocity="2.5" />
  </joint>
  <link name="zed_link" />
  <joint name="zed_joint" type="fixed">
    <origin xyz="0.065512 0.060005 0.47598" rpy="-1.9199 0 -1.5708" />
    <parent link="torso_link4" />
    <child link="zed_link" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="left_arm_base_link" />
  <joint name="left_arm_base_joint" type="fixed">
    <origin xyz="0.00077694 0.097234 0.30285" rpy="0 0 0" />
    <parent link="torso_link4" />
    <child link="left_arm_base_link" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="left_arm_link1" />
  <joint name="left_arm_joint1" type="revolute">
    <origin xyz="-0.0011149 0.0446 0" rpy="0 0 0" />
    <parent link="left_arm_base_link" />
    <child link="left_arm_link1" />
    <axis xyz="0 1 0" />
    <limit lower="-2.8798" upper="2.8798" effort="40" velocity="20.944" />
  </joint>
  <link name="left_arm_link2" />
  <joint name="left_arm_joint2" type="revolute">
    <origin xyz="0 0.1061 0" rpy="0 0 0" />
    <parent link="left_arm_link1" />
    <child link="left_arm_link2" />
    <axis xyz="0 0 -1" />
    <limit lower="0" upper="3.2289" effort="40" velocity="20.944" />
  </joint>
  <link name="left_arm_link3" />
  <joint name="left_arm_joint3" type="revolute">
    <origin xyz="-0.34928 0.019998 0" rpy="0 0 0" />
    <parent link="left_arm_link2" />
    <child link="left_arm_link3" />
    <axis xyz="0 0 -1" />
    <limit lower="-3.3161" upper="0" effort="27" velocity="7.5398" />
  </joint>
  <link name="left_arm_link4" />
  <joint name="left_arm_joint4" type="revolute">
    <origin xyz="0.02735 0.069767 0" rpy="0 0 0" />
    <parent link="left_arm_link3" />
    <child link="left_arm_link4" />
    <axis xyz="1 0 0" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <link name="left_arm_link5" />
  <joint name="left_arm_joint5" type="revolute">
    <origin xyz="0.2463 -0.00049894 0" rpy="0 0 0" />
    <parent link="left_arm_link4" />
    <child link="left_arm_link5" />
    <axis xyz="0 1 0" />
    <limit lower="-1.6581" upper="1.6581" effort="7" velocity="25.133" />
  </joint>
  <link name="left_arm_link6" />
  <joint name="left_arm_joint6" type="revolute">
    <origin xyz="0.058249 0.00050025 0" rpy="0 0 0" />
    <parent link="left_arm_link5" />
    <child link="left_arm_link6" />
    <axis xyz="1 0 0" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <link name="left_realsense_link" />
  <joint name="left_realsense_joint" type="fixed">
    <origin xyz="0.098768 0.0021071 0.05055" rpy="-2.0071 0.0077831 -1.5708" />
    <parent link="left_arm_link6" />
    <child link="left_realsense_link" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="left_gripper_link" />
  <joint name="left_gripper_joint" type="fixed">
    <origin xyz="0.1039 0 0" rpy="0 0 0" />
    <parent link="left_arm_link6" />
    <child link="left_gripper_link" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="left_gripper_finger_link1" />
  <joint name="left_gripper_finger_joint1" type="prismatic">
    <origin xyz="0.03689 0.013453 0.00012067" rpy="0 0 0" />
    <parent link="left_gripper_link" />
    <child link="left_gripper_finger_link1" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="0.05" effort="100" velocity="0.25" />
  </joint>
  <link name="left_gripper_finger_link2" />
  <joint name="left_gripper_finger_joint2" type="prismatic">
    <origin xyz="0.03689 -0.013453 -0.00012053" rpy="0 0 0" />
    <parent link="left_gripper_link" />
    <child link="left_gripper_finger_link2" />
    <axis xyz="0 -1 0" />
    <limit lower="0" upper="0.05" effort="100" velocity="0.25" />
  </joint>
  <link name="right_arm_base_link" />
  <joint name="right_arm_base_joint" type="fixed">
    <origin xyz="0.00077778 -0.097235 0.30285" rpy="0 0 0" />
    <parent link="torso_link4" />
    <child link="right_arm_base_link" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="right_arm_link1" />
  <joint name="right_arm_joint1" type="revolute">
    <origin xyz="-0.0011145 -0.0446 0" rpy="0 0 0" />
    <parent link="right_arm_base_link" />
    <child link="right_arm_link1" />
    <axis xyz="0 -1 0" />
    <limit lower="-2.8798" upper="2.8798" effort="40" velocity="20.944" />
  </joint>
  <link name="right_arm_link2" />
  <joint name="right_arm_joint2" type="revolute">
    <origin xyz="0 -0.1061 0" rpy="0 0 0" />
    <parent link="right_arm_link1" />
    <child link="right_arm_link2" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="3.2289" effort="40" velocity="20.944" />
  </joint>
  <link name="right_arm_link3" />
  <joint name="right_arm_joint3" type="revolute">
    <origin xyz="-0.34928 -0.020002 0" rpy="0 0 0" />
    <parent link="right_arm_link2" />
    <child link="right_arm_link3" />
    <axis xyz="0 0 1" />
    <limit lower="-3.3161" upper="0" effort="27" velocity="7.5398" />
  </joint>
  <link name="right_arm_link4" />
  <joint name="right_arm_joint4" type="revolute">
    <origin xyz="0.02735 -0.069767 0" rpy="0 0 0" />
    <parent link="right_arm_link3" />
    <child link="right_arm_link4" />
    <axis xyz="1 0 0" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <link name="right_arm_link5" />
  <joint name="right_arm_joint5" type="revolute">
    <origin xyz="0.2463 0.00050106 0" rpy="0 0 0" />
    <parent link="right_arm_link4" />
    <child link="right_arm_link5" />
    <axis xyz="0 -1 0" />
    <limit lower="-1.6581" upper="1.6581" effort="7" velocity="25.133" />
  </joint>
  <link name="right_arm_link6" />
  <joint name="right_arm_joint6" type="revolute">
    <origin xyz="0.058249 -0.00049975 0" rpy="0 0 0" />
    <parent link="right_arm_link5" />
    <child link="right_arm_link6" />
    <axis xyz="1 0 0" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <link name="right_realsense_link" />
  <joint name="right_realsense_joint" type="fixed">
    <origin xyz="0.098762 0.0021071 0.05055" rpy="-2.0071 0.0077831 -1.5708" />
    <parent link="right_arm_link6" />
    <child link="right_realsense_link" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="right_gripper_link" />
  <joint name="right_gripper_joint" type="fixed">
    <origin xyz="0.1039 0 0" rpy="0 0 0" />
    <parent link="right_arm_link6" />
    <child link="right_gripper_link" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="right_gripper_finger_link1" />
  <joint name="right_gripper_finger_joint1" type="prismatic">
    <origin xyz="0.03689 -0.013453 -0.00012053" rpy="0 0 0" />
    <parent link="right_gripper_link" />
    <child link="right_gripper_finger_link1" />
    <axis xyz="0 -1 0" />
    <limit lower="0" upper="0.05" effort="100" velocity="0.25" />
  </joint>
  <link name="right_gripper_finger_link2" />
  <joint name="right_gripper_finger_joint2" type="prismatic">
    <origin xyz="0.03689 0.013453 0.00012067" rpy="0 0 0" />
    <parent link="right_gripper_link" />
    <child link="right_gripper_finger_link2" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="0.05" effort="100" velocity="0.25" />
  </joint>
</robot>
