<?xml version="1.0"?>
<!-- Kinematics of the Techman TM12 (6R, nominal model): TechmanRobotInc/tmr_ros2 @ 684faab, tm_description/urdf/tm12-nominal.urdf;
     BSD 3-Clause License, Copyright (c) 2019-2024, TECHMAN ROBOT INC.
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="tm12">
  <link name="link_0" />
  <joint name="joint_1" type="revolute">
    <parent link="link_0" />
    <child link="link_1" />
    <origin rpy="0.000000 -0.000000 0.000000" xyz="0.000000 0.000000 0.165200" />
    <axis xyz="0 0 1" />
    <limit effort="353" lower="-4.71238898038469" upper="4.71238898038469" velocity="2.0943951023931953" />
  </joint>
  <link name="link_1" />
  <joint name="joint_2" type="revolute">
    <parent link="link_1" />
    <child link="link_2" />
    <origin rpy="-1.570796 -1.570796 0.000000" xyz="0.000000 0.000000 0.000000" />
    <axis xyz="0 0 1" />
    <limit effort="353" lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0943951023931953" />
  </joint>
  <link name="link_2" />
  <joint name="joint_3" type="revolute">
    <parent link="link_2" />
    <child link="link_3" />
    <origin rpy="0.000000 -0.000000 0.000000" xyz="0.636100 0.000000 0.000000" />
    <axis xyz="0 0 1" />
    <limit effort="157" lower="-2.897246558310587" upper="2.897246558310587" velocity="3.141592653589793" />
  </joint>
  <link name="link_3" />
  <joint name="joint_4" type="revolute">
    <parent link="link_3" />
    <child link="link_4" />
    <origin rpy="0.000000 -0.000000 1.570796" xyz="0.557900 0.000000 -0.156300" />
    <axis xyz="0 0 1" />
    <limit effort="54" lower="-3.141592653589793" upper="3.141592653589793" velocity="3.141592653589793" />
  </joint>
  <link name="link_4" />
  <joint name="joint_5" type="revolute">
    <parent link="link_4" />
    <child link="link_5" />
    <origin rpy="1.570796 -0.000000 0.000000" xyz="0.000000 -0.106000 0.000000" />
    <axis xyz="0 0 1" />
    <limit effort="54" lower="-3.141592653589793" upper="3.141592653589793" velocity="3.141592653589793" />
  </joint>
  <link name="link_5" />
  <joint name="joint_6" type="revolute">
    <parent link="link_5" />
    <child link="link_6" />
    <origin rpy="1.570796 -0.000000 0.000000" xyz="0.000000 -0.113150 0.000000" />
    <axis xyz="0 0 1" />
    <limit effort="54" lower="-4.71238898038469" upper="4.71238898038469" velocity="3.141592653589793" />
  </joint>
  <link name="link_6" />
  <link name="base" />
  <joint name="base_fixed_joint" type="fixed">
    <parent link="base" />
    <child link="link_0" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
  </joint>
  <link name="flange" />
  <joint name="flange_fixed_joint" type="fixed">
    <parent link="link_6" />
    <child link="flange" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
  </joint>
</robot>
