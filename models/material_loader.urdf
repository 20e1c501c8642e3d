<?xml version="1.0"?>
<!--
  The redundant non-serial compound material loader of Haug & De Sapio (2025), §3,
  in URDF with compound: extension elements (docs/urdf.md). The same machine as
  models/material_loader.yaml, with the physical data of
  docs/material_loader.md: planar in the x-y plane, gravity along -y, SI units.
  k = 7 coordinates, n = 5 inputs, m = 3 outputs, n - m = 2 self-motion coordinates.

  The URDF tree carries the six bodies and their joints; the lift cylinder (a linear
  actuator whose length q3 is a coordinate not in any joint) and the bar CD (a
  fixed-length loop closure) are extension elements, as are the named points, the
  inputs and outputs, the initial configuration, gravity and the proximity limit.
-->
<robot name="material_loader" xmlns:compound="https://compound.dev/urdf">

  <compound:parameter name="L_CD" value="sqrt(0.8275^2 + 0.5^2)"/>  <!-- bar CD, ~0.966828 -->
  <compound:gravity xyz="0 -9.81 0"/>

  <!-- The root link is the fixed ground. -->
  <link name="ground"/>

  <link name="carriage">
    <inertial>
      <origin xyz="0 0.3 0"/>
      <mass value="20"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="2.0"/>
    </inertial>
    <collision>
      <origin xyz="0 0.3 0"/>
      <geometry><box size="0.8 0.6 0.2"/></geometry>
    </collision>
    <compound:point name="A1" xyz="0 0 0"/>
  </link>

  <link name="lift">
    <inertial>
      <mass value="4"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
    <collision>
      <geometry><box size="0.25 0.25 0.2"/></geometry>
    </collision>
    <compound:point name="A2" xyz="0 0 0"/>
  </link>

  <link name="boom">
    <inertial>
      <origin xyz="1 0 0"/>
      <mass value="8"/>
      <!-- slender bar m L^2 / 12 = 8 * 2^2 / 12 -->
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="2.6666666666666665"/>
    </inertial>
    <collision>
      <!-- capsule from (0,0,0) to (2,0,0): URDF capsules lie along the local z axis -->
      <origin xyz="1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.08" length="2"/></geometry>
    </collision>
    <compound:point name="A3" xyz="1 0 0"/>  <!-- s_A2A3 = 1 -->
  </link>

  <link name="stick">
    <inertial>
      <origin xyz="1 0 0"/>
      <mass value="5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="1.6666666666666667"/>
    </inertial>
    <collision>
      <origin xyz="1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.05" length="2"/></geometry>
    </collision>
    <compound:point name="B1" xyz="0 0 0"/>
    <compound:point name="B2" xyz="2 0 0"/>  <!-- L3 = 2 -->
  </link>

  <link name="slider">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.01"/>
    </inertial>
    <collision>
      <geometry><box size="0.15 0.15 0.2"/></geometry>
    </collision>
    <compound:point name="C" xyz="0 0 0"/>
  </link>

  <link name="bucket">
    <inertial>
      <origin xyz="0.3 -0.2 0"/>
      <mass value="6"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.4"/>
    </inertial>
    <collision>
      <origin xyz="0.3 -0.15 0"/>
      <geometry><box size="0.6 0.5 0.2"/></geometry>
    </collision>
    <compound:point name="D2" xyz="0 0.5 0"/>  <!-- s_D1D2 = 0.5 -->
  </link>

  <joint name="carriage_slide" type="prismatic" compound:coordinate="q1">
    <parent link="ground"/>
    <child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" effort="10000" velocity="1"/>
  </joint>

  <joint name="lift_slide" type="prismatic" compound:coordinate="q2">
    <parent link="carriage"/>
    <child link="lift"/>
    <axis xyz="0 1 0"/>
    <limit lower="1.0" upper="3.0" effort="10000" velocity="1"/>
  </joint>

  <!-- Boom pivot at A2, angle q4 from world x (passive): continuous, no limits. -->
  <joint name="boom_pivot" type="continuous" compound:coordinate="q4">
    <parent link="lift"/>
    <child link="boom"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Stick telescopes along the boom: B1 = A2 + q5 e(q4). -->
  <joint name="stick_slide" type="prismatic" compound:coordinate="q5">
    <parent link="boom"/>
    <child link="stick"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.2" upper="1.5" effort="10000" velocity="1"/>
  </joint>

  <!-- Slider along the stick: C = B1 + q6 e(q4). -->
  <joint name="slider_slide" type="prismatic" compound:coordinate="q6">
    <parent link="stick"/>
    <child link="slider"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.8" upper="1.45" effort="10000" velocity="1"/>
  </joint>

  <!-- Bucket pivot at B2, relative angle q7 (passive). -->
  <joint name="bucket_pivot" type="continuous" compound:coordinate="q7">
    <parent link="stick"/>
    <child link="bucket"/>
    <origin xyz="2 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Lift cylinder from A1 (carriage) to A3 (boom): Phi1 = 1/2 (|r_A3 - r_A1|^2 - q3^2). -->
  <compound:actuator name="lift_cylinder" type="linear" coordinate="q3" lower="1.5" upper="2.9">
    <compound:from link="carriage" point="A1"/>
    <compound:to link="boom" point="A3"/>
  </compound:actuator>

  <!-- Bar CD of fixed length: Phi2 = 1/2 (|r_D2 - r_C|^2 - L_CD^2). -->
  <compound:distance name="bar_CD" length="L_CD">
    <compound:a link="slider" point="C"/>
    <compound:b link="bucket" point="D2"/>
  </compound:distance>

  <!-- q in the paper's order (the default would be the order of appearance). -->
  <compound:coordinates order="q1 q2 q3 q4 q5 q6 q7"/>

  <compound:inputs coordinates="q1 q2 q3 q5 q6"/>

  <compound:output name="x_B2" link="stick" point="B2" component="x"/>
  <compound:output name="y_B2" link="stick" point="B2" component="y"/>
  <compound:output name="q7" coordinate="q7"/>

  <!-- The paper's q0 = (0, 2, sqrt 5, 0, 0.5, 1.1725, 0); it satisfies Phi = 0 exactly. -->
  <compound:initial coordinate="q1" value="0"/>
  <compound:initial coordinate="q2" value="2"/>
  <compound:initial coordinate="q3" value="sqrt(5)"/>
  <compound:initial coordinate="q4" value="0"/>
  <compound:initial coordinate="q5" value="0.5"/>
  <compound:initial coordinate="q6" value="1.1725"/>
  <compound:initial coordinate="q7" value="0"/>

  <!-- The bucket must not come within 5 cm of the carriage. -->
  <compound:proximity a="bucket" b="carriage" margin="0.05"/>
</robot>
