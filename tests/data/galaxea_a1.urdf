<?xml version="1.0"?>
<!-- Kinematics of the Galaxea A1 arm (6R; the tests use the chain to arm_seg6): userguide-galaxea/URDF @ a915b30,
     A1/urdf/A1_URDF_0607_0028.urdf; BSD (its package.xml).
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="A1_URDF_0607_0028">
  <link name="base_link" />
  <link name="arm_seg1" />
  <joint name="arm_joint1" type="revolute">
    <origin xyz="-0.0011147 0 0.0892" rpy="0 0 3.1416" />
    <parent link="base_link" />
    <child link="arm_seg1" />
    <axis xyz="0 0 1" />
    <limit lower="-2.8798" upper="2.8798" effort="40" velocity="20.944" />
  </joint>
  <link name="arm_seg2" />
  <joint name="arm_joint2" type="revolute">
    <origin xyz="0 -4E-05 0.0615" rpy="1.5708 0 0" />
    <parent link="arm_seg1" />
    <child link="arm_seg2" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="3.1415" effort="40" velocity="20.944" />
  </joint>
  <link name="arm_seg3" />
  <joint name="arm_joint3" type="revolute">
    <origin xyz="0.34928 0.02 0" rpy="0 0 1.5708" />
    <parent link="arm_seg2" />
    <child link="arm_seg3" />
    <axis xyz="0 0 1" />
    <limit lower="-3.3161" upper="0" effort="27" velocity="7.5398" />
  </joint>
  <link name="arm_seg4" />
  <joint name="arm_joint4" type="revolute">
    <origin xyz="0.07 -0.00395 -4E-05" rpy="-1.5708 1.5708 0" />
    <parent link="arm_seg3" />
    <child link="arm_seg4" />
    <axis xyz="0 0 1" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <link name="arm_seg5" />
  <joint name="arm_joint5" type="revolute">
    <origin xyz="0 0 0.2776" rpy="-1.5708 0 3.1416" />
    <parent link="arm_seg4" />
    <child link="arm_seg5" />
    <axis xyz="0 0 1" />
    <limit lower="-1.6581" upper="1.6581" effort="7" velocity="25.133" />
  </joint>
  <link name="arm_seg6" />
  <joint name="arm_joint6" type="revolute">
    <origin xyz="0 -0.1575 -0.00023266" rpy="1.5708 0 0" />
    <parent link="arm_seg5" />
    <child link="arm_seg6" />
    <axis xyz="0 0 1" />
    <limit lower="-2.8798" upper="2.8798" effort="7" velocity="25.133" />
  </joint>
  <link name="gripper1" />
  <joint name="gripper1_axis" type="fixed">
    <origin xyz="0.014 -0.011914 0.003125" rpy="1.5708 -1.5708 3.1415" />
    <parent link="arm_seg6" />
    <child link="gripper1" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="0.03" effort="200" velocity="0.25" />
  </joint>
  <link name="gripper2" />
  <joint name="gripper2_axis" type="fixed">
    <origin xyz="-0.014 0.011914 0.003125" rpy="-1.5708 -1.5708 3.1415" />
    <parent link="arm_seg6" />
    <child link="gripper2" />
    <axis xyz="0 0 1" />
    <limit lower="0" upper="0.03" effort="200" velocity="0.25" />
  </joint>
</robot>
