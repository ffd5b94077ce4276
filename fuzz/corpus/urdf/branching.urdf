<?xml version="1.0"?>
<!-- A small branching tree: a torso (revolute about z) carrying two arms, one with a continuous
     joint and one with a prismatic joint, a fixed sensor frame, a rotated <inertial> origin
     and a mimic joint. Used by tests/urdf.rs. -->
<robot name="branching">
  <link name="world_base">
    <inertial><origin xyz="0 0 0.05"/><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="torso">
    <inertial><origin xyz="0 0 0.2" rpy="0.3 0 0"/><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial>
  </link>
  <link name="left_upper"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="left_lower"><inertial><origin xyz="0.1 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial></link>
  <link name="right_upper"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="right_slider"><inertial><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="sensor"><inertial><origin xyz="0 0.01 0"/><mass value="0.2"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <joint name="torso_yaw" type="revolute">
    <parent link="world_base"/><child link="torso"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <joint name="left_shoulder" type="continuous">
    <parent link="torso"/><child link="left_upper"/>
    <origin xyz="0 0.2 0.4" rpy="0 0.5 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper"/><child link="left_lower"/>
    <origin xyz="0.2 0 0"/><axis xyz="1 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
    <mimic joint="left_shoulder" multiplier="0.5" offset="0.1"/>
  </joint>
  <joint name="right_shoulder" type="revolute">
    <parent link="torso"/><child link="right_upper"/>
    <origin xyz="0 -0.2 0.4" rpy="0 -0.5 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="right_slide" type="prismatic">
    <parent link="right_upper"/><child link="right_slider"/>
    <origin xyz="0.2 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="100" velocity="0.5"/>
  </joint>
  <joint name="sensor_mount" type="fixed">
    <parent link="torso"/><child link="sensor"/>
    <origin xyz="0.05 0 0.5" rpy="0 0 1.0"/>
  </joint>
</robot>
