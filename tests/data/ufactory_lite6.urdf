<?xml version="1.0"?>
<!-- Kinematics of the UFACTORY Lite 6 (6R): xArm-Developer/xarm_ros @ 0b5118e,
     xarm_description/urdf/xarm_device.urdf.xacro robot_type:=lite dof:=6 expanded with xacro 2.1.1 (PyPI);
     BSD 3-Clause License, Copyright (c) 2018, UFACTORY Inc.
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="UF_ROBOT">
  <link name="world" />
  <joint name="world_joint" type="fixed">
    <parent link="world" />
    <child link="link_base" />
    <origin rpy="0 0 0" xyz="0 0 0" />
  </joint>
  <link name="link_base" />
  <link name="link1" />
  <joint name="joint1" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0.2435" />
    <parent link="link_base" />
    <child link="link1" />
    <axis xyz="0 0 1" />
    <limit effort="50.0" lower="-6.283185307179586" upper="6.283185307179586" velocity="3.14" />
  </joint>
  <link name="link2" />
  <joint name="joint2" type="revolute">
    <origin rpy="1.5708 -1.5708 3.1416" xyz="0 0 0" />
    <parent link="link1" />
    <child link="link2" />
    <axis xyz="0 0 1" />
    <limit effort="50.0" lower="-2.61799" upper="2.61799" velocity="3.14" />
  </joint>
  <link name="link3" />
  <joint name="joint3" type="revolute">
    <origin rpy="-3.1416 0 1.5708" xyz="0.2002 0 0" />
    <parent link="link2" />
    <child link="link3" />
    <axis xyz="0 0 1" />
    <limit effort="32.0" lower="-0.061087" upper="5.235988" velocity="3.14" />
  </joint>
  <link name="link4" />
  <joint name="joint4" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0.087 -0.22761 0" />
    <parent link="link3" />
    <child link="link4" />
    <axis xyz="0 0 1" />
    <limit effort="32.0" lower="-6.283185307179586" upper="6.283185307179586" velocity="3.14" />
  </joint>
  <link name="link5" />
  <joint name="joint5" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0 0 0" />
    <parent link="link4" />
    <child link="link5" />
    <axis xyz="0 0 1" />
    <limit effort="32.0" lower="-2.1642" upper="2.1642" velocity="3.14" />
  </joint>
  <link name="link6" />
  <joint name="joint6" type="revolute">
    <origin rpy="-1.5708 0 0" xyz="0 0.0625 0" />
    <parent link="link5" />
    <child link="link6" />
    <axis xyz="0 0 1" />
    <limit effort="20.0" lower="-6.283185307179586" upper="6.283185307179586" velocity="3.14" />
  </joint>
  <link name="link_eef" />
  <joint name="joint_eef" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0" />
    <parent link="link6" />
    <child link="link_eef" />
  </joint>
</robot>
