<?xml version="1.0"?>
<!-- Kinova Gen3 7-DoF from Kinovarobotics/ros_kortex, commit fc60c725730f1b320c803fe418201da903316422, -->
<!-- kortex_description/arms/gen3/7dof/urdf/GEN3_URDF_V12.urdf. License: BSD-3-Clause (LICENSE of ros_kortex). -->
<!-- Kinematics only: <visual>, <collision>, <inertial>, <gazebo>, <transmission> and comments removed; links and joints verbatim. -->
<robot name="GEN3_URDF_V12">
  <link name="base_link"/>
  <link name="Shoulder_Link"/>
  <joint name="Actuator1" type="continuous">
    <origin xyz="0 0 0.15643" rpy="3.1416 2.7629E-18 -4.9305E-36"/>
    <parent link="base_link"/>
    <child link="Shoulder_Link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="0.8727"/>
  </joint>
  <link name="HalfArm1_Link"/>
  <joint name="Actuator2" type="revolute">
    <origin xyz="0 0.005375 -0.12838" rpy="1.5708 2.1343E-17 -1.1102E-16"/>
    <parent link="Shoulder_Link"/>
    <child link="HalfArm1_Link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" effort="39" velocity="0.8727"/>
  </joint>
  <link name="HalfArm2_Link"/>
  <joint name="Actuator3" type="continuous">
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5708 1.2326E-32 -2.9122E-16"/>
    <parent link="HalfArm1_Link"/>
    <child link="HalfArm2_Link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="0.8727"/>
  </joint>
  <link name="ForeArm_Link"/>
  <joint name="Actuator4" type="revolute">
    <origin xyz="0 0.006375 -0.21038" rpy="1.5708 -6.6954E-17 -1.6653E-16"/>
    <parent link="HalfArm2_Link"/>
    <child link="ForeArm_Link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" effort="39" velocity="0.8727"/>
  </joint>
  <link name="SphericalWrist1_Link"/>
  <joint name="Actuator5" type="continuous">
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5708 2.2204E-16 -6.373E-17"/>
    <parent link="ForeArm_Link"/>
    <child link="SphericalWrist1_Link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="0.8727"/>
  </joint>
  <link name="SphericalWrist2_Link"/>
  <joint name="Actuator6" type="revolute">
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5708 9.2076E-28 -8.2157E-15"/>
    <parent link="SphericalWrist1_Link"/>
    <child link="SphericalWrist2_Link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.23" upper="2.23" effort="9" velocity="0.8727"/>
  </joint>
  <link name="Bracelet_Link"/>
  <joint name="Actuator7" type="continuous">
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5708 -5.5511E-17 9.6396E-17"/>
    <parent link="SphericalWrist2_Link"/>
    <child link="Bracelet_Link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="0.8727"/>
  </joint>
  <link name="EndEffector_Link"/>
  <joint name="EndEffector" type="fixed">
    <origin xyz="0 0 -0.0615250000000001" rpy="3.14159265358979 1.09937075168372E-32 0"/>
    <parent link="Bracelet_Link"/>
    <child link="EndEffector_Link"/>
    <axis xyz="0 0 0"/>
  </joint>
</robot>
