<?xml version="1.0"?>
<robot name="bad">
  <gazebo><plugin name="x"><deep><deeper/></deep></plugin></gazebo>
  <link name="base"><visual><geometry><mesh filename="package://nowhere/x.stl"/></geometry></visual></link>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="1 1 0"/></joint>
  <transmission name="t"><type>x</type></transmission>
</robot>
