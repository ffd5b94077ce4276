<?xml version="1.0"?>
<!DOCTYPE robot [
  <!-- dimensions, m -->
  <!ENTITY l "0.5">
  <!ENTITY up "0 0 &l;">
  <!ENTITY name "arm &amp; &#34;co&#34;">
  <!ELEMENT robot ANY>
  <!ATTLIST joint type CDATA #REQUIRED>
]>
<robot name="&name;">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 &l;"/><mass value="1"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="&up;"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
