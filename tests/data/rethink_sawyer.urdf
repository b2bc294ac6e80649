<?xml version="1.0"?>
<!-- Kinematics of the Rethink Robotics Sawyer (7R; the tests use the chain to right_hand): RethinkRobotics sawyer_robot
     (sawyer_description), as packaged for MATLAB's Robotics System Toolbox in Daniella1/urdf_files_dataset, rethinkSawyer.urdf;
     Apache-2.0. Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="sawyer">
  <link name="base" />
  <link name="torso" />
  <link name="pedestal" />
  <link name="controller_box" />
  <joint name="controller_box_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0.0 0.0 0.0" />
    <parent link="base" />
    <child link="controller_box" />
  </joint>
  <link name="pedestal_feet" />
  <joint name="pedestal_feet_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0.0 0.0 0.0" />
    <parent link="base" />
    <child link="pedestal_feet" />
  </joint>
  <joint name="torso_t0" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0" />
    <parent link="base" />
    <child link="torso" />
  </joint>
  <joint name="pedestal_fixed" type="fixed">
    <origin rpy="0 0 0" xyz="0.0 0.0 0.0" />
    <parent link="base" />
    <child link="pedestal" />
  </joint>
  <joint name="right_arm_mount" type="fixed">
    <origin rpy="0 0 0" xyz="0.0 0.0 0.0" />
    <parent link="base" />
    <child link="right_arm_base_link" />
  </joint>
  <link name="right_arm_base_link" />
  <link name="right_l0" />
  <joint name="right_j0" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0.08" />
    <parent link="right_arm_base_link" />
    <child link="right_l0" />
    <axis xyz="0 0 1" />
    <limit effort="80.0" lower="-3.0503" upper="3.0503" velocity="1.74" />
  </joint>
  <link name="head" />
  <joint name="head_pan" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0.2965" />
    <parent link="right_l0" />
    <child link="head" />
    <axis xyz="0 0 1" />
    <limit effort="8" lower="-5.1477" upper="0.9559" velocity="1.8" />
  </joint>
  <link name="right_torso_itb" />
  <joint name="right_torso_itb" type="fixed">
    <origin rpy="0 -1.57079632679 0" xyz="-.055 0 .22" />
    <parent link="right_l0" />
    <child link="right_torso_itb" />
    <axis xyz="0 0 1" />
  </joint>
  <link name="right_l1" />
  <joint name="right_j1" type="revolute">
    <origin rpy="-1.57079632679 1.57079632679 0" xyz="0.081 0.05 0.237" />
    <parent link="right_l0" />
    <child link="right_l1" />
    <axis xyz="0 0 1" />
    <limit effort="80.0" lower="-3.8183" upper="2.2824" velocity="1.328" />
  </joint>
  <link name="right_l2" />
  <joint name="right_j2" type="revolute">
    <origin rpy="1.57079632679 0 0" xyz="0 -0.14 0.1425" />
    <parent link="right_l1" />
    <child link="right_l2" />
    <axis xyz="0 0 1" />
    <limit effort="40.0" lower="-3.0514" upper="3.0514" velocity="1.957" />
  </joint>
  <link name="right_l3" />
  <joint name="right_j3" type="revolute">
    <origin rpy="-1.57079632679 0 0" xyz="0 -0.042 0.26" />
    <parent link="right_l2" />
    <child link="right_l3" />
    <axis xyz="0 0 1" />
    <limit effort="40.0" lower="-3.0514" upper="3.0514" velocity="1.957" />
  </joint>
  <link name="right_l4" />
  <joint name="right_j4" type="revolute">
    <origin rpy="1.57079632679 0 0" xyz="0 -0.125 -0.1265" />
    <parent link="right_l3" />
    <child link="right_l4" />
    <axis xyz="0 0 1" />
    <limit effort="9.0" lower="-2.9842" upper="2.9842" velocity="3.485" />
  </joint>
  <link name="right_arm_itb" />
  <joint name="right_arm_itb" type="fixed">
    <origin rpy="0 -1.57079632679 0" xyz="-.055 0 .075" />
    <parent link="right_l4" />
    <child link="right_arm_itb" />
    <axis xyz="0 0 1" />
  </joint>
  <link name="right_l5" />
  <joint name="right_j5" type="revolute">
    <origin rpy="-1.57079632679 0 0" xyz="0 0.031 0.275" />
    <parent link="right_l4" />
    <child link="right_l5" />
    <axis xyz="0 0 1" />
    <limit effort="9.0" lower="-2.9842" upper="2.9842" velocity="3.485" />
  </joint>
  <link name="right_hand_camera" />
  <joint name="right_hand_camera" type="fixed">
    <origin rpy="0 1.57079632679 0" xyz="0.039552 -0.033 0.0695" />
    <parent link="right_l5" />
    <child link="right_hand_camera" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="right_wrist" />
  <joint name="right_wrist" type="fixed">
    <origin rpy="1.57079632679 0 0" xyz="0 0 0.10541" />
    <parent link="right_l5" />
    <child link="right_wrist" />
    <axis xyz="0 0 0" />
  </joint>
  <link name="right_l6" />
  <joint name="right_j6" type="revolute">
    <origin rpy="-1.57079632679 -0.17453 3.1416" xyz="0 -0.11 0.1053" />
    <parent link="right_l5" />
    <child link="right_l6" />
    <axis xyz="0 0 1" />
    <limit effort="9.0" lower="-4.7104" upper="4.7104" velocity="4.545" />
  </joint>
  <link name="right_hand" />
  <joint name="right_hand" type="fixed">
    <origin rpy="0 0 1.570796" xyz="0 0 0.0245" />
    <axis xyz="0 0 1" />
    <parent link="right_l6" />
    <child link="right_hand" />
  </joint>
  <link name="screen" />
  <joint name="display_joint" type="fixed">
    <origin rpy="1.57079632679 0 1.57079632679" xyz="0.03 0.0 0.105" />
    <parent link="head" />
    <child link="screen" />
  </joint>
  <link name="head_camera" />
  <joint name="head_camera" type="fixed">
    <origin rpy="-2.1293 0 -1.57079632679" xyz="0.0228027 0 0.216572" />
    <parent link="head" />
    <child link="head_camera" />
    <axis xyz="0 0 0" />
  </joint>
</robot>
