<?xml version="1.0"?>
<robot name="chain8_open" xmlns:compound="https://compound.dev/urdf">
  <compound:gravity xyz="0 -9.81 0"/>
  <link name="ground"/>
  <link name="link1">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link3">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link4">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link5">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link6">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link7">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link8">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
    <compound:point name="tip" xyz="1 0 0"/>
  </link>
  <joint name="j1" type="revolute"><parent link="ground"/><child link="link1"/>
    <origin xyz="0.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j4" type="revolute"><parent link="link3"/><child link="link4"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j5" type="revolute"><parent link="link4"/><child link="link5"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j6" type="revolute"><parent link="link5"/><child link="link6"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j7" type="revolute"><parent link="link6"/><child link="link7"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j8" type="revolute"><parent link="link7"/><child link="link8"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <compound:initial coordinate="j1" value="0.0"/>
  <compound:initial coordinate="j2" value="0.6981317007977318"/>
  <compound:initial coordinate="j3" value="0.6981317007977318"/>
  <compound:initial coordinate="j4" value="0.6981317007977318"/>
  <compound:initial coordinate="j5" value="0.6981317007977318"/>
  <compound:initial coordinate="j6" value="0.6981317007977318"/>
  <compound:initial coordinate="j7" value="0.6981317007977318"/>
  <compound:initial coordinate="j8" value="0.6981317007977318"/>
</robot>
