<?xml version="1.0"?>
<!-- Kinematics of the Doosan Robotics E0509 (6R cobot): doosan-robotics/doosan-robot @ ab24968,
     dsr_description/urdf/e0509.urdf; BSD 3-Clause License, Copyright (c) 2019, Doosan Robotics Inc.
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed. -->
<robot name="e0509">
  <link name="base"/>
  <joint name="fixed" type="fixed">
      <parent link="base" />
      <child link="base_0" />
   </joint>
  <link name="base_0"/>
  <joint name="joint1" type="revolute">
      <parent link="base_0" />
      <child link="link1" />
      <origin rpy="0 0 0" xyz="0 0 0.2045" />
      <axis xyz="0 0 1" />
      <limit effort="194" lower="-6.2832" upper="6.2832" velocity="3.1416" />
   </joint>
  <link name="link1"/>
  <joint name="joint2" type="revolute">
      <parent link="link1" />
      <child link="link2" />
      <origin rpy="0     -1.5708     -1.5708" xyz="0  0  0" />
      <axis xyz="0 0 1" />
      <limit effort="194" lower="-6.2832" upper="6.2832" velocity="3.1416" />
   </joint>
  <link name="link2"/>
  <joint name="joint3" type="revolute">
      <parent link="link2" />
      <child link="link3" />
      <origin rpy="0           0      1.5708" xyz="0.373           0           0" />
      <axis xyz="0 0 1" />
      <limit effort="194" lower="-2.7053" upper="2.7053" velocity="3.1416" />
   </joint>
  <link name="link3"/>
  <joint name="joint4" type="revolute">
      <parent link="link3" />
      <child link="link4" />
      <origin rpy="1.5708           0           0" xyz="0      -0.373           0" />
      <axis xyz="0 0 1" />
      <limit effort="66" lower="-6.2832" upper="6.2832" velocity="3.927" />
   </joint>
  <link name="link4"/>
  <joint name="joint5" type="revolute">
      <parent link="link4" />
      <child link="link5" />
      <origin rpy="-1.5708           0           0" xyz="0  0  0" />
      <axis xyz="0 0 1" />
      <limit effort="66" lower="-6.2832" upper="6.2832" velocity="3.927" />
   </joint>
  <link name="link5"/>
  <joint name="joint6" type="revolute">
      <parent link="link5" />
      <child link="link6" />
      <origin rpy="1.5708           0           0" xyz="0     -0.1725           0" />
      <axis xyz="0 0 1" />
      <limit effort="66" lower="-6.2832" upper="6.2832" velocity="3.927" />
   </joint>
  <link name="link6"/>
</robot>
