<?xml version="1.0"?>
<!-- Kinematics of the RealMan GEN72 (7R): RealManRobot/ros2_rm_robot @ dbbe6ba, rm_description/urdf/rm_gen72.urdf;
     Apache License 2.0, Copyright 2024 realman-robotics.
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="rm_gen72_description">
  <link name="base_link" />
  <link name="Link1" />
  <joint name="joint1" type="revolute">
    <origin xyz="0 0 0.218" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="Link1" />
    <axis xyz="0 0 1" />
    <limit lower="-3.0014" upper="3.0014" effort="25" velocity="3.141" />
  </joint>
  <link name="Link2" />
  <joint name="joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5708 0 0" />
    <parent link="Link1" />
    <child link="Link2" />
    <axis xyz="0 0 1" />
    <limit lower="-1.8323" upper="1.8323" effort="25" velocity="3.141" />
  </joint>
  <link name="Link3" />
  <joint name="joint3" type="revolute">
    <origin xyz="0 -0.28 0" rpy="1.5708 0 0" />
    <parent link="Link2" />
    <child link="Link3" />
    <axis xyz="0 0 1" />
    <limit lower="-3.0014" upper="3.0014" effort="25" velocity="3.141" />
  </joint>
  <link name="Link4" />
  <joint name="joint4" type="revolute">
    <origin xyz="0.04 0 0" rpy="1.5708 0 0" />
    <parent link="Link3" />
    <child link="Link4" />
    <axis xyz="0 0 1" />
    <limit lower="-2.8792" upper="0.9597" effort="25" velocity="3.141" />
  </joint>
  <link name="Link5" />
  <joint name="joint5" type="revolute">
    <origin xyz="-0.019 0.2525 0" rpy="-1.5708 0 0" />
    <parent link="Link4" />
    <child link="Link5" />
    <axis xyz="0 0 1" />
    <limit lower="-3.0014" upper="3.0014" effort="5" velocity="3.141" />
  </joint>
  <link name="Link6" />
  <joint name="joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5708 0 0" />
    <parent link="Link5" />
    <child link="Link6" />
    <axis xyz="0 0 1" />
    <limit lower="-1.707" upper="1.783" effort="5" velocity="3.141" />
  </joint>
  <link name="Link7" />
  <joint name="joint7" type="revolute">
    <origin xyz="0.0742 0.067 0" rpy="0 0 1.5708" />
    <parent link="Link6" />
    <child link="Link7" />
    <axis xyz="0 1 0" />
    <limit lower="-3.0014" upper="3.0014" effort="5" velocity="3.141" />
  </joint>
</robot>
