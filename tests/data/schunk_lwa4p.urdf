<?xml version="1.0"?>
<!-- Kinematics of the Schunk LWA 4P (6R): ipa320/schunk_modular_robotics schunk_description/urdf/lwa4p,
     as expanded by Daniella1/urdf_files_dataset @ 81f4cda, urdf_files/random/xacro_generated/schunk_modular_robotics/
     schunk_description/urdf/schunk_lwa4p.urdf; Apache License 2.0 (the dataset's LICENSE.txt for these files).
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="lwa4p">
  <link name="world" />
  <joint name="arm_podest_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0.052" />
    <parent link="world" />
    <child link="arm_podest_link" />
  </joint>
  <link name="arm_podest_link" />
  <joint name="arm_base_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0.10" />
    <parent link="arm_podest_link" />
    <child link="arm_base_link" />
  </joint>
  <link name="arm_base_link" />
  <joint name="arm_1_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0" />
    <parent link="arm_base_link" />
    <child link="arm_1_link" />
    <axis xyz="0 0 1" />
    <limit effort="370" lower="-2.947" upper="2.947" velocity="1.26" />
  </joint>
  <link name="arm_1_link" />
  <joint name="arm_2_joint" type="revolute">
    <origin rpy="1.5708 0 0" xyz="0 0 0" />
    <parent link="arm_1_link" />
    <child link="arm_2_link" />
    <axis xyz="0 0 1" />
    <limit effort="370" lower="-2.947" upper="2.947" velocity="1.26" />
  </joint>
  <link name="arm_2_link" />
  <joint name="arm_3_joint" type="revolute">
    <origin rpy="0 3.14159 0" xyz="0 0.350 0" />
    <parent link="arm_2_link" />
    <child link="arm_3_link" />
    <axis xyz="0 0 1" />
    <limit effort="176" lower="-2.694" upper="2.694" velocity="1.26" />
  </joint>
  <link name="arm_3_link" />
  <joint name="arm_4_joint" type="revolute">
    <origin rpy="-1.5708 3.14159 0" xyz="0 0 0" />
    <parent link="arm_3_link" />
    <child link="arm_4_link" />
    <axis xyz="0 0 1" />
    <limit effort="176" lower="-2.947" upper="2.947" velocity="1.26" />
  </joint>
  <link name="arm_4_link" />
  <joint name="arm_5_joint" type="revolute">
    <origin rpy="1.5708 0 3.14159" xyz="0 0.005263 0.305" />
    <parent link="arm_4_link" />
    <child link="arm_5_link" />
    <axis xyz="0 0 1" />
    <limit effort="41.6" lower="-2.947" upper="2.947" velocity="1.26" />
  </joint>
  <link name="arm_5_link" />
  <joint name="arm_6_joint" type="revolute">
    <origin rpy="-1.5708 0 0" xyz="0 0 0" />
    <parent link="arm_5_link" />
    <child link="arm_6_link" />
    <axis xyz="0 0 1" />
    <limit effort="20.1" lower="-2.947" upper="2.947" velocity="1.26" />
  </joint>
  <link name="arm_6_link" />
</robot>
