<?xml version="1.0"?>
<robot name="chain16_closed" xmlns:compound="https://compound.dev/urdf">
  <compound:gravity xyz="0 -9.81 0"/>
  <link name="ground">
    <compound:point name="P" xyz="-0.9324722294043615 0.36124166618715425 0"/>
  </link>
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
  </link>
  <link name="link9">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link10">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link11">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link12">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link13">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link14">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link15">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link16">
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
  <joint name="j9" type="revolute"><parent link="link8"/><child link="link9"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j10" type="revolute"><parent link="link9"/><child link="link10"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j11" type="revolute"><parent link="link10"/><child link="link11"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j12" type="revolute"><parent link="link11"/><child link="link12"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j13" type="revolute"><parent link="link12"/><child link="link13"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j14" type="revolute"><parent link="link13"/><child link="link14"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j15" type="revolute"><parent link="link14"/><child link="link15"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j16" type="revolute"><parent link="link15"/><child link="link16"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <compound:coincident name="pin_tip" planar="true" normal="z">
    <compound:a link="link16" point="tip"/>
    <compound:b link="ground" point="P"/>
  </compound:coincident>
  <compound:inputs coordinates="j1 j2 j3 j4 j5 j6 j7 j8 j9 j10 j11 j12 j13 j14"/>
  <compound:initial coordinate="j1" value="0.0"/>
  <compound:initial coordinate="j2" value="0.36959913571644626"/>
  <compound:initial coordinate="j3" value="0.36959913571644626"/>
  <compound:initial coordinate="j4" value="0.36959913571644626"/>
  <compound:initial coordinate="j5" value="0.36959913571644626"/>
  <compound:initial coordinate="j6" value="0.36959913571644626"/>
  <compound:initial coordinate="j7" value="0.36959913571644626"/>
  <compound:initial coordinate="j8" value="0.36959913571644626"/>
  <compound:initial coordinate="j9" value="0.36959913571644626"/>
  <compound:initial coordinate="j10" value="0.36959913571644626"/>
  <compound:initial coordinate="j11" value="0.36959913571644626"/>
  <compound:initial coordinate="j12" value="0.36959913571644626"/>
  <compound:initial coordinate="j13" value="0.36959913571644626"/>
  <compound:initial coordinate="j14" value="0.36959913571644626"/>
  <compound:initial coordinate="j15" value="0.36959913571644626"/>
  <compound:initial coordinate="j16" value="0.36959913571644626"/>
</robot>
