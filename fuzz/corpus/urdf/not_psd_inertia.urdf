<?xml version="1.0"?>
<!-- A placeholder link inertia that is not PSD (eigenvalues 3, -1, 1), welded to a heavy link:
     the moving body's merged inertia is PSD, so it loads with a note in Robot.warnings. -->
<robot name="bad">
  <link name="base"></link>
  <link name="heavy"><inertial><mass value="10"/><inertia ixx="5" iyy="5" izz="5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="2" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="heavy"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="heavy"/><child link="l1"/></joint>
</robot>
