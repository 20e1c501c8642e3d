<?xml version="1.0"?>
<!--
  arm7: a 7-axis redundant serial arm written for this project (plain URDF plus a
  few compound: elements, docs/urdf.md). Anthropomorphic S-R-S layout of the usual
  lightweight-arm proportions: shoulder at 0.36 m, elbow 0.42 m above it, wrist
  0.40 m further, 0.126 m to the flange. Link masses 1.1-4 kg; every inertial frame
  is rotated (rpy) and every inertia has products, so the link-frame tensors are full.

  k = n = 7 joint coordinates (all inputs: no compound:inputs, so every joint is
  actuated), m = 3 outputs (the tool centre point), n - m = 4 self-motion coordinates.
  The flange is massless on a fixed joint: it is merged into link7, together with
  its point tcp and its collision sphere.
-->
<robot name="arm7" xmlns:compound="https://compound.dev/urdf">

  <link name="world"/>

  <link name="link0">
    <inertial>
      <origin xyz="-0.012 0 0.07" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0231" ixy="0" ixz="0.0004" iyy="0.0256" iyz="0" izz="0.0212"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.07"/>
      <geometry><cylinder radius="0.09" length="0.14"/></geometry>
    </collision>
  </link>

  <link name="link1">
    <inertial>
      <origin xyz="0 -0.021 0.122" rpy="0.05 0 0.1"/>
      <mass value="3.9"/>
      <inertia ixx="0.0331" ixy="0.0002" ixz="-0.0003" iyy="0.0329" iyz="0.0041" izz="0.0123"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.11"/>
      <geometry><capsule radius="0.07" length="0.14"/></geometry>
    </collision>
  </link>

  <link name="link2">
    <inertial>
      <origin xyz="0.0003 0.059 0.042" rpy="-0.2 0.03 0"/>
      <mass value="3.6"/>
      <inertia ixx="0.0305" ixy="-0.0001" ixz="0.0002" iyy="0.0110" iyz="-0.0046" izz="0.0304"/>
    </inertial>
    <collision>
      <origin xyz="0 0.1 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.07" length="0.16"/></geometry>
    </collision>
  </link>

  <link name="link3">
    <inertial>
      <origin xyz="0 0.03 0.13" rpy="0.1 -0.05 0.25"/>
      <mass value="3.0"/>
      <inertia ixx="0.0251" ixy="0.0001" ixz="0.0002" iyy="0.0238" iyz="-0.0031" izz="0.0076"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.11"/>
      <geometry><capsule radius="0.065" length="0.15"/></geometry>
    </collision>
  </link>

  <link name="link4">
    <inertial>
      <origin xyz="0 0.067 0.034" rpy="0.3 0 -0.15"/>
      <mass value="2.7"/>
      <inertia ixx="0.0172" ixy="0.0002" ixz="-0.0001" iyy="0.0064" iyz="0.0029" izz="0.0165"/>
    </inertial>
    <collision>
      <origin xyz="0 0.09 0" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.06" length="0.14"/></geometry>
    </collision>
  </link>

  <link name="link5">
    <inertial>
      <origin xyz="0.0001 0.021 0.076" rpy="-0.12 0.08 0.4"/>
      <mass value="1.8"/>
      <inertia ixx="0.0101" ixy="-0.0001" ixz="0.0001" iyy="0.0087" iyz="0.0027" izz="0.0034"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.09"/>
      <geometry><capsule radius="0.055" length="0.12"/></geometry>
    </collision>
  </link>

  <link name="link6">
    <inertial>
      <origin xyz="0 0.0006 0.0004" rpy="0.7 0.2 -0.3"/>
      <mass value="1.4"/>
      <inertia ixx="0.0036" ixy="0.0001" ixz="-0.0002" iyy="0.0047" iyz="0.0004" izz="0.0031"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>

  <link name="link7">
    <inertial>
      <origin xyz="0.002 -0.001 0.02" rpy="0 0 0.6"/>
      <mass value="1.1"/>
      <inertia ixx="0.0012" ixy="0.00005" ixz="0.00003" iyy="0.0011" iyz="-0.00004" izz="0.0018"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.02"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
    </collision>
  </link>

  <!-- Massless tool flange on a fixed joint: merged into link7. -->
  <link name="flange">
    <collision>
      <origin xyz="0 0 0.06"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <compound:point name="tcp" xyz="0 0 0.1"/>
  </link>

  <joint name="base_mount" type="fixed">
    <parent link="world"/>
    <child link="link0"/>
    <origin xyz="0.1 -0.05 0.02" rpy="0 0 0.3"/>
  </joint>

  <joint name="joint1" type="revolute">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1575"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="320" velocity="1.48"/>
  </joint>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.2025" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="320" velocity="1.48"/>
  </joint>

  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0.2045 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="176" velocity="1.75"/>
  </joint>

  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.09" upper="2.09" effort="176" velocity="1.31"/>
  </joint>

  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0.1845 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="110" velocity="2.27"/>
  </joint>

  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="40" velocity="2.36"/>
  </joint>

  <!-- The last axis is tilted 2 degrees in the link6 frame (a calibrated axis). -->
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0.081 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0.0348995 0.9993908"/>
    <limit lower="-3.05" upper="3.05" effort="40" velocity="2.36"/>
  </joint>

  <joint name="flange_mount" type="fixed">
    <parent link="link7"/>
    <child link="flange"/>
    <origin xyz="0 0 0.045" rpy="0 0 0.7853981633974483"/>
  </joint>

  <compound:output name="tcp_x" link="flange" point="tcp" component="x"/>
  <compound:output name="tcp_y" link="flange" point="tcp" component="y"/>
  <compound:output name="tcp_z" link="flange" point="tcp" component="z"/>

  <compound:initial coordinate="joint2" value="0.5"/>
  <compound:initial coordinate="joint4" value="-1.2"/>
  <compound:initial coordinate="joint6" value="0.7"/>

  <!-- Keep the wrist off the base. -->
  <compound:proximity a="link6" b="link0" margin="0.05" stiffness="50" delta="0.01"/>
</robot>
