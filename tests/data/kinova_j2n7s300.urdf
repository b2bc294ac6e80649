<?xml version="1.0"?>
<!-- Kinematics of the Kinova JACO2 7-DoF, non-spherical wrist (j2n7s300; the tests use the chain to j2n7s300_end_effector):
     Kinovarobotics/kinova-ros via Daniella1/urdf_files_dataset, j2n7s300_standalone.urdf; BSD-3-Clause.
     Links emptied, joints verbatim; visual, collision, inertial, gazebo and transmission removed -->
<robot name="j2n7s300">
  <link name="root" />
  <link name="world" />
  <joint name="connect_root_and_world" type="fixed">
    <child link="root" />
    <parent link="world" />
    <origin rpy="0 0 0" xyz="0 0 0" />
  </joint>
  <link name="j2n7s300_link_base" />
  <joint name="j2n7s300_joint_base" type="fixed">
    <parent link="root" />
    <child link="j2n7s300_link_base" />
    <axis xyz="0 0 0" />
    <origin rpy="0 0 0" xyz="0 0 0" />
  </joint>
  <link name="j2n7s300_link_1" />
  <joint name="j2n7s300_joint_1" type="continuous">
    <parent link="j2n7s300_link_base" />
    <child link="j2n7s300_link_1" />
    <axis xyz="0 0 1" />
    <limit effort="40" velocity="0.6283185307179586" />
    <origin rpy="0 3.141592653589793 0" xyz="0 0 0.15675" />
  </joint>
  <link name="j2n7s300_link_2" />
  <joint name="j2n7s300_joint_2" type="revolute">
    <parent link="j2n7s300_link_1" />
    <child link="j2n7s300_link_2" />
    <axis xyz="0 0 1" />
    <limit effort="80" lower="0.5235987755982988" upper="5.759586531581287" velocity="0.6283185307179586" />
    <origin rpy="-1.5707963267948966 0 3.141592653589793" xyz="0 0.0016 -0.11875" />
  </joint>
  <link name="j2n7s300_link_3" />
  <joint name="j2n7s300_joint_3" type="continuous">
    <parent link="j2n7s300_link_2" />
    <child link="j2n7s300_link_3" />
    <axis xyz="0 0 1" />
    <limit effort="40" velocity="0.6283185307179586" />
    <origin rpy="1.5707963267948966 0 3.141592653589793" xyz="0 -0.205 0" />
  </joint>
  <link name="j2n7s300_link_4" />
  <joint name="j2n7s300_joint_4" type="revolute">
    <parent link="j2n7s300_link_3" />
    <child link="j2n7s300_link_4" />
    <axis xyz="0 0 1" />
    <limit effort="40" lower="0.5235987755982988" upper="5.759586531581287" velocity="0.6283185307179586" />
    <origin rpy="1.5707963267948966 0 3.141592653589793" xyz="0 0 -0.205" />
  </joint>
  <link name="j2n7s300_link_5" />
  <joint name="j2n7s300_joint_5" type="continuous">
    <parent link="j2n7s300_link_4" />
    <child link="j2n7s300_link_5" />
    <axis xyz="0 0 1" />
    <limit effort="20" velocity="0.8377580409572781" />
    <origin rpy="-1.5707963267948966 0 3.141592653589793" xyz="0 0.2073 -0.0114" />
  </joint>
  <link name="j2n7s300_link_6" />
  <joint name="j2n7s300_joint_6" type="continuous">
    <parent link="j2n7s300_link_5" />
    <child link="j2n7s300_link_6" />
    <axis xyz="0 0 1" />
    <limit effort="20" velocity="0.8377580409572781" />
    <origin rpy="1.0471975511965976 0 3.141592653589793" xyz="0 -0.03703 -0.06414" />
  </joint>
  <link name="j2n7s300_link_7" />
  <joint name="j2n7s300_joint_7" type="continuous">
    <parent link="j2n7s300_link_6" />
    <child link="j2n7s300_link_7" />
    <axis xyz="0 0 1" />
    <limit effort="20" velocity="0.8377580409572781" />
    <origin rpy="1.0471975511965976 0 3.141592653589793" xyz="0 -0.03703 -0.06414" />
  </joint>
  <link name="j2n7s300_end_effector" />
  <joint name="j2n7s300_joint_end_effector" type="fixed">
    <parent link="j2n7s300_link_7" />
    <child link="j2n7s300_end_effector" />
    <axis xyz="0 0 0" />
    <origin rpy="3.141592653589793 0 1.5707963267948966" xyz="0 0 -0.1600" />
  </joint>
  <link name="j2n7s300_link_finger_1" />
  <joint name="j2n7s300_joint_finger_1" type="revolute">
    <parent link="j2n7s300_link_7" />
    <child link="j2n7s300_link_finger_1" />
    <axis xyz="0 0 1" />
    <origin rpy="-1.7047873384941834 0.6476144647144773 1.67317415161155" xyz="0.00279 0.03126 -0.11467" />
    <limit effort="2" lower="0" upper="1.51" velocity="1" />
  </joint>
  <link name="j2n7s300_link_finger_tip_1" />
  <joint name="j2n7s300_joint_finger_tip_1" type="revolute">
    <parent link="j2n7s300_link_finger_1" />
    <child link="j2n7s300_link_finger_tip_1" />
    <axis xyz="0 0 1" />
    <origin rpy="0 0 0" xyz="0.044 -0.003 0" />
    <limit effort="2" lower="0" upper="2" velocity="1" />
  </joint>
  <link name="j2n7s300_link_finger_2" />
  <joint name="j2n7s300_joint_finger_2" type="revolute">
    <parent link="j2n7s300_link_7" />
    <child link="j2n7s300_link_finger_2" />
    <axis xyz="0 0 1" />
    <origin rpy="-1.570796327 .649262481663582 -1.38614049188413" xyz="0.02226 -0.02707 -0.11482" />
    <limit effort="2" lower="0" upper="1.51" velocity="1" />
  </joint>
  <link name="j2n7s300_link_finger_tip_2" />
  <joint name="j2n7s300_joint_finger_tip_2" type="revolute">
    <parent link="j2n7s300_link_finger_2" />
    <child link="j2n7s300_link_finger_tip_2" />
    <axis xyz="0 0 1" />
    <origin rpy="0 0 0" xyz="0.044 -0.003 0" />
    <limit effort="2" lower="0" upper="2" velocity="1" />
  </joint>
  <link name="j2n7s300_link_finger_3" />
  <joint name="j2n7s300_joint_finger_3" type="revolute">
    <parent link="j2n7s300_link_7" />
    <child link="j2n7s300_link_finger_3" />
    <axis xyz="0 0 1" />
    <origin rpy="-1.570796327 .649262481663582 -1.75545216211587" xyz="-0.02226 -0.02707 -0.11482" />
    <limit effort="2" lower="0" upper="1.51" velocity="1" />
  </joint>
  <link name="j2n7s300_link_finger_tip_3" />
  <joint name="j2n7s300_joint_finger_tip_3" type="revolute">
    <parent link="j2n7s300_link_finger_3" />
    <child link="j2n7s300_link_finger_tip_3" />
    <axis xyz="0 0 1" />
    <origin rpy="0 0 0" xyz="0.044 -0.003 0" />
    <limit effort="2" lower="0" upper="2" velocity="1" />
  </joint>
</robot>
