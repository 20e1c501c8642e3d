<?xml version="1.0"?>
<robot name="chain2_closed" xmlns:compound="https://compound.dev/urdf">
  <compound:gravity xyz="0 -9.81 0"/>
  <link name="ground">
    <compound:point name="P" xyz="0.5000000000000002 0.8660254037844387 0"/>
  </link>
  <link name="link1">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
    <compound:point name="tip" xyz="1 0 0"/>
  </link>
  <joint name="j1" type="revolute"><parent link="ground"/><child link="link1"/>
    <origin xyz="0.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <compound:coincident name="pin_tip" planar="true" normal="z">
    <compound:a link="link2" point="tip"/>
    <compound:b link="ground" point="P"/>
  </compound:coincident>
  <compound:inputs coordinates=""/>
  <compound:initial coordinate="j1" value="0.0"/>
  <compound:initial coordinate="j2" value="2.0943951023931953"/>
</robot>
