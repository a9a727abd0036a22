<?xml version="1.0"?>
<!-- mrkit test robot: revolute, prismatic, continuous and fixed joints with non-trivial rpy
     origins, off-diagonal inertias, inertial frames rotated against their links, a fixed link on
     the chain, a fixed gripper branch (gripper and fingers), a payload fixed below the tool frame,
     and a movable branch off the chain (sensor arm, left out of the chain's dynamics). -->
<robot name="mixed">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="10"/>
      <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.2"/></inertial>
  </link>
  <link name="mount">
    <inertial><origin xyz="0 0 0.02"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="mount_joint" type="fixed">
    <parent link="base_link"/><child link="mount"/>
    <origin xyz="0.1 0.2 0.05" rpy="0.1 -0.2 0.3"/>
  </joint>

  <link name="link1">
    <inertial><origin xyz="0.05 0.02 0.15" rpy="0.3 0.2 0.1"/><mass value="3.2"/>
      <inertia ixx="0.05" ixy="0.004" ixz="-0.003" iyy="0.06" iyz="0.002" izz="0.03"/></inertial>
    <visual><geometry><mesh filename="package://nowhere/meshes/link1.stl"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute">
    <parent link="mount"/><child link="link1"/>
    <origin xyz="0 0 0.3" rpy="0.2 0.1 -0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="150" velocity="2.1"/>
  </joint>

  <link name="link2">
    <inertial><origin xyz="-0.02 0.1 0.05" rpy="-0.4 0.1 0.9"/><mass value="1.5"/>
      <inertia ixx="0.02" ixy="-0.001" ixz="0.002" iyy="0.025" iyz="0.0015" izz="0.015"/></inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.1 0 0.4" rpy="-0.3 0.5 0.2"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-0.2" upper="0.3" effort="400" velocity="0.5"/>
  </joint>

  <link name="link3">
    <inertial><origin xyz="0.15 0.01 -0.02" rpy="0.0 0.3 -0.2"/><mass value="2.0"/>
      <inertia ixx="0.01" ixy="0.0005" ixz="0.0007" iyy="0.04" iyz="-0.0004" izz="0.04"/></inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.0 0.2 0.1" rpy="1.0 0 0.5"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit effort="80" velocity="3.0"/>
  </joint>

  <link name="link3b">
    <inertial><origin xyz="0.02 0 0.05"/><mass value="0.7"/>
      <inertia ixx="0.003" ixy="0" ixz="0.0002" iyy="0.004" iyz="0" izz="0.002"/></inertial>
  </link>
  <joint name="j3_fixed" type="fixed">
    <parent link="link3"/><child link="link3b"/>
    <origin xyz="0.3 0 0" rpy="0 0.7 0"/>
  </joint>

  <link name="link4">
    <inertial><origin xyz="0 0.01 0.06" rpy="0.5 0.5 0.5"/><mass value="1.1"/>
      <inertia ixx="0.004" ixy="0.0003" ixz="0" iyy="0.005" iyz="0.0001" izz="0.003"/></inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="link3b"/><child link="link4"/>
    <origin xyz="0 0 0.2" rpy="0.4 -0.6 1.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.9" effort="30" velocity="4.0"/>
  </joint>

  <!-- fixed gripper branch off the chain -->
  <link name="gripper">
    <inertial><origin xyz="0.01 0 0.03" rpy="0.1 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0008" ixy="0.0001" ixz="0" iyy="0.0009" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="gripper_joint" type="fixed">
    <parent link="link4"/><child link="gripper"/>
    <origin xyz="0.05 0.05 0" rpy="0.2 0.3 0.4"/>
  </joint>
  <link name="finger_left">
    <inertial><origin xyz="0 0.01 0.02"/><mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00001"/></inertial>
  </link>
  <joint name="finger_left_joint" type="fixed">
    <parent link="gripper"/><child link="finger_left"/>
    <origin xyz="0 0.02 0.06"/>
  </joint>
  <link name="finger_right">
    <inertial><origin xyz="0 -0.01 0.02"/><mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00001"/></inertial>
  </link>
  <joint name="finger_right_joint" type="fixed">
    <parent link="gripper"/><child link="finger_right"/>
    <origin xyz="0 -0.02 0.06" rpy="0 0 3.14159"/>
  </joint>

  <!-- the end-effector frame, with a payload fixed below it -->
  <link name="tool0"/>
  <joint name="tool_joint" type="fixed">
    <parent link="link4"/><child link="tool0"/>
    <origin xyz="0 0 0.15" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="payload">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="payload_joint" type="fixed">
    <parent link="tool0"/><child link="payload"/>
    <origin xyz="0 0 0.02"/>
  </joint>

  <!-- a movable branch off the chain: left out of the chain -->
  <link name="sensor_arm">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
  </link>
  <joint name="sensor_joint" type="revolute">
    <parent link="link2"/><child link="sensor_arm"/>
    <origin xyz="0 -0.1 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>
</robot>
