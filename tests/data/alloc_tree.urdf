<?xml version="1.0"?>
<!-- A small branching tree for tests: a trunk, two branches, a prismatic joint, a general axis. -->
<robot name="alloc_tree">
  <link name="base"/>
  <link name="trunk"><inertial><mass value="2"/><origin xyz="0 0 0.2"/><inertia ixx="0.02" iyy="0.02" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="left"><inertial><mass value="1"/><origin xyz="0.1 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="right"><inertial><mass value="1"/><origin xyz="0 0.1 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="slider"><inertial><mass value="0.5"/><origin xyz="0 0 0.05"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"><inertial><mass value="0.3"/><origin xyz="0.02 0.01 0"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j_trunk" type="revolute"><parent link="base"/><child link="trunk"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j_left" type="revolute"><parent link="trunk"/><child link="left"/><origin xyz="0 0.1 0.4" rpy="0.3 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j_right" type="revolute"><parent link="trunk"/><child link="right"/><origin xyz="0 -0.1 0.4" rpy="0 0.2 0.1"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j_slider" type="prismatic"><parent link="left"/><child link="slider"/><origin xyz="0.2 0 0"/><axis xyz="0 0 1"/><limit lower="-0.3" upper="0.3" effort="10" velocity="2"/></joint>
  <joint name="j_tip" type="revolute"><parent link="right"/><child link="tip"/><origin xyz="0 0.2 0" rpy="0.1 0.2 0.3"/><axis xyz="0.6 0 0.8"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
</robot>
