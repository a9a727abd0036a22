<?xml version="1.0"?>
<!-- mrkit test robot: a torso with two arms and a head; sub-chains are chosen from it. -->
<robot name="tree">
  <link name="torso"/>
  <link name="chest">
    <inertial><origin xyz="0 0 0.2"/><mass value="8"/>
      <inertia ixx="0.2" ixy="0.01" ixz="0" iyy="0.25" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="torso_yaw" type="revolute">
    <parent link="torso"/><child link="chest"/>
    <origin xyz="0 0 0.8" rpy="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="300" velocity="1"/>
  </joint>

  <link name="left_upper">
    <inertial><origin xyz="0 0.15 0" rpy="0.2 0 0"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.005" iyz="0.0005" izz="0.02"/></inertial>
  </link>
  <joint name="left_shoulder" type="revolute">
    <parent link="chest"/><child link="left_upper"/>
    <origin xyz="0 0.2 0.4" rpy="-0.5 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="left_lower">
    <inertial><origin xyz="0 0.12 0.01"/><mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0.0004" iyy="0.003" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper"/><child link="left_lower"/>
    <origin xyz="0 0.3 0" rpy="0 0.2 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="60" velocity="2"/>
  </joint>
  <link name="left_hand">
    <inertial><origin xyz="0 0.05 0"/><mass value="0.4"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="left_wrist" type="revolute">
    <parent link="left_lower"/><child link="left_hand"/>
    <origin xyz="0 0.25 0" rpy="0.3 0.1 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="3"/>
  </joint>

  <link name="right_upper">
    <inertial><origin xyz="0 -0.15 0"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="right_shoulder" type="revolute">
    <parent link="chest"/><child link="right_upper"/>
    <origin xyz="0 -0.2 0.4" rpy="0.5 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="right_lower">
    <inertial><origin xyz="0 -0.1 0" rpy="0 0 0.4"/><mass value="1.0"/>
      <inertia ixx="0.008" ixy="0.0002" ixz="0" iyy="0.002" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="right_slide" type="prismatic">
    <parent link="right_upper"/><child link="right_lower"/>
    <origin xyz="0 -0.3 0" rpy="0 0 -0.2"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.2" effort="200" velocity="0.3"/>
  </joint>
  <link name="right_hand">
    <inertial><origin xyz="0 -0.05 0"/><mass value="0.4"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="right_wrist" type="continuous">
    <parent link="right_lower"/><child link="right_hand"/>
    <origin xyz="0 -0.25 0" rpy="0 0.4 0"/><axis xyz="0 0 1"/>
  </joint>

  <link name="head">
    <inertial><origin xyz="0 0 0.1"/><mass value="3"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="head_pan" type="continuous">
    <parent link="chest"/><child link="head"/>
    <origin xyz="0 0 0.6"/><axis xyz="0 0 1"/>
  </joint>
</robot>
