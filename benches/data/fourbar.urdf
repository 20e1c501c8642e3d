<?xml version="1.0"?>
<!-- planar four-bar: ground pivots O=(0,0), C=(2,0); crank 1 m, coupler 2 m,
     rocker 1.5 m; uniform slender bars 1 kg/m; gravity -y.  The URDF tree has
     no loop: the coupler-rocker pin D is the compound:coincident below (and the
     "loop" of fourbar_state.json for Pinocchio). -->
<robot name="fourbar" xmlns:compound="https://compound.dev/urdf">
  <compound:gravity xyz="0 -9.81 0"/>
  <link name="ground"/>
  <link name="crank">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="coupler">
    <inertial><origin xyz="1.0 0 0" rpy="0 0 0"/><mass value="2.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.6666666666666666" iyz="0" izz="0.6666666666666666"/></inertial>
    <compound:point name="D" xyz="2.0 0 0"/>
  </link>
  <link name="rocker">
    <inertial><origin xyz="0.75 0 0" rpy="0 0 0"/><mass value="1.5"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.28125" iyz="0" izz="0.28125"/></inertial>
    <compound:point name="D" xyz="1.5 0 0"/>
  </link>
  <joint name="j_crank" type="revolute"><parent link="ground"/><child link="crank"/>
    <origin xyz="0.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j_coupler" type="revolute"><parent link="crank"/><child link="coupler"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j_rocker" type="revolute"><parent link="ground"/><child link="rocker"/>
    <origin xyz="2.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <compound:coincident name="pin_D" planar="true" normal="z">
    <compound:a link="coupler" point="D"/>
    <compound:b link="rocker" point="D"/>
  </compound:coincident>
  <compound:inputs coordinates="j_crank"/>
  <compound:initial coordinate="j_crank" value="1.0471975511965976"/>
  <compound:initial coordinate="j_coupler" value="-0.7554323113484815"/>
  <compound:initial coordinate="j_rocker" value="1.2901429945501923"/>
</robot>
