<?xml version="1.0"?>
<!-- Kinematics of the UFACTORY xArm 7 (7R): xArm-Developer/xarm_ros @ 0b5118e,
     xarm_description/urdf/xarm_device.urdf.xacro robot_type:=xarm dof:=7 expanded with xacro 2.1.1 (PyPI);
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
    <origin rpy="0 0 0" xyz="0 0 0.267" />
    <parent link="link_base" />
    <child link="link1" />
    <axis xyz="0 0 1" />
    <limit effort="50" lower="-6.283185307179586" upper="6.283185307179586" velocity="3.14" />
  </joint>
  <link name="link2" />
  <joint name="joint2" type="revolute">
    <origin rpy="-1.5708 0 0" xyz="0 0 0" />
    <parent link="link1" />
    <child link="link2" />
    <axis xyz="0 0 1" />
    <limit effort="50" lower="-2.059" upper="2.0944" velocity="3.14" />
  </joint>
  <link name="link3" />
  <joint name="joint3" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0 -0.293 0" />
    <parent link="link2" />
    <child link="link3" />
    <axis xyz="0 0 1" />
    <limit effort="30" lower="-6.283185307179586" upper="6.283185307179586" velocity="3.14" />
  </joint>
  <link name="link4" />
  <joint name="joint4" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0.0525 0 0" />
    <parent link="link3" />
    <child link="link4" />
    <axis xyz="0 0 1" />
    <limit effort="30" lower="-0.19198" upper="3.927" velocity="3.14" />
  </joint>
  <link name="link5" />
  <joint name="joint5" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0.0775 -0.3425 0" />
    <parent link="link4" />
    <child link="link5" />
    <axis xyz="0 0 1" />
    <limit effort="30" lower="-6.283185307179586" upper="6.283185307179586" velocity="3.14" />
  </joint>
  <link name="link6" />
  <joint name="joint6" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0 0 0" />
    <parent link="link5" />
    <child link="link6" />
    <axis xyz="0 0 1" />
    <limit effort="20" lower="-1.69297" upper="3.141592653589793" velocity="3.14" />
  </joint>
  <link name="link7" />
  <joint name="joint7" type="revolute">
    <origin rpy="-1.5708 0 0" xyz="0.076 0.097 0" />
    <parent link="link6" />
    <child link="link7" />
    <axis xyz="0 0 1" />
    <limit effort="20" lower="-6.283185307179586" upper="6.283185307179586" velocity="3.14" />
  </joint>
  <link name="link_eef" />
  <joint name="joint_eef" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0" />
    <parent link="link7" />
    <child link="link_eef" />
  </joint>
</robot>
