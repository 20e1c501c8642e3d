<?xml version="1.0"?>
<!--
  Generated from models/forestry_crane.yaml by models/tools/yaml_to_urdf.py: edit the YAML
  and regenerate. The same machine in URDF with compound: extension elements
  (docs/urdf.md); tests/machines_urdf.rs checks that both compile to the same
  model. The YAML's comments follow.

  A knuckle-boom forestry crane (the loader crane of a forwarder or harvester):
  slewing column on the machine frame (revolute about the vertical axis, driven by
  a hydraulic slewing motor), main boom raised by the boom cylinder, jib (folding
  boom) folded by the jib cylinder through its usual linkage (a rocker on the main
  boom and a link to the jib's heel: a closed four-bar loop), and a telescopic
  extension in the jib (its cylinder's stroke is the prismatic coordinate).
  k = 7 coordinates, n = 4 inputs (slew, boom and jib cylinder lengths, extension),
  m = 3 outputs (the crane tip x, y, z, where the rotator and grapple hang):
  n - m = 1, the classic redundant hydraulic manipulator.

  Dimensions and masses: the 7-10 m reach class of forwarder cranes (lifting
  moment about 80-100 kN m, crane weight about 1.2-1.5 t without grapple):
  column 2.0 m with the boom foot on top, main boom 4.0 m, jib 3.3 m plus a 1.6 m
  extension (reach at full extension about 8.5 m), rotator and grapple 200 kg
  lumped in the extension. Masses are engineering estimates of that class;
  inertias of slender rods, m L^2 / 12. The link is a massless bar (a distance
  constraint); the cylinders are massless (docs/format.md §8).

  Frames: world z up, gravity -z; the column's x axis points along the boom.
  Boom, rocker and jib rotate about -y of their parent's frame (positive =
  raising) and their x axes run along them. q0: boom 0.6 rad up, jib -1.9 rad and
  rocker 1.0 rad relative to the boom, extension 0.5 m; cylinder lengths and the
  link length are the distances at q0 (to 12 digits), so q0 closes every loop.
-->
<robot name="forestry_crane" xmlns:compound="https://compound.dev/urdf">

  <compound:parameter name="boom_length" value="4"/>
  <compound:parameter name="link_length" value="0.450668409802"/>
  <compound:gravity xyz="0 0 -9.81"/>

  <!-- The root link is the fixed ground. -->
  <link name="ground"/>

  <link name="column">
    <inertial>
      <origin xyz="0 0 1"/>
      <mass value="400"/>
      <!-- ixx = 400 * 2^2 / 12; iyy = 400 * 2^2 / 12 -->
      <inertia ixx="133.33333333333334" ixy="0" ixz="0" iyy="133.33333333333334" iyz="0" izz="8"/>
    </inertial>
    <collision>
      <!-- capsule from [0, 0, 0] to [0, 0, 2]: URDF capsules lie along local z -->
      <origin xyz="0 0 1"/>
      <geometry><capsule radius="0.18" length="2"/></geometry>
    </collision>
    <compound:point name="boom_cyl_base" xyz="0.35 0 0.7"/>
  </link>

  <link name="boom">
    <inertial>
      <origin xyz="2 0 0"/>
      <mass value="380"/>
      <!-- iyy = 380 * boom_length^2 / 12; izz = 380 * boom_length^2 / 12 -->
      <inertia ixx="3" ixy="0" ixz="0" iyy="506.6666666666667" iyz="0" izz="506.6666666666667"/>
    </inertial>
    <collision>
      <!-- capsule from [0, 0, 0] to [boom_length, 0, 0]: URDF capsules lie along local z -->
      <origin xyz="2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.12" length="4"/></geometry>
    </collision>
    <compound:point name="boom_cyl_eye" xyz="1.1 0 -0.25"/>
    <compound:point name="jib_cyl_base" xyz="1.4 0 0.35"/>
  </link>

  <link name="rocker">
    <inertial>
      <origin xyz="0.22 0 0"/>
      <mass value="25"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.45" iyz="0" izz="0.45"/>
    </inertial>
    <collision>
      <!-- capsule from [0, 0, 0] to [0.45, 0, 0]: URDF capsules lie along local z -->
      <origin xyz="0.225 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.04" length="0.45"/></geometry>
    </collision>
    <compound:point name="link_eye" xyz="0.45 0 0"/>
  </link>

  <link name="jib">
    <inertial>
      <origin xyz="1.5 0 0"/>
      <mass value="260"/>
      <!-- iyy = 260 * 3.7^2 / 12; izz = 260 * 3.7^2 / 12 -->
      <inertia ixx="2" ixy="0" ixz="0" iyy="296.61666666666673" iyz="0" izz="296.61666666666673"/>
    </inertial>
    <collision>
      <!-- capsule from [-0.4, 0, 0] to [3.3, 0, 0]: URDF capsules lie along local z -->
      <origin xyz="1.45 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.1" length="3.6999999999999997"/></geometry>
    </collision>
    <compound:point name="heel" xyz="-0.4 0 0"/>
  </link>

  <link name="extension">
    <inertial>
      <origin xyz="2 0 0"/>
      <mass value="310"/>
      <!-- iyy = 310 * 2.4^2 / 12; izz = 310 * 2.4^2 / 12 -->
      <inertia ixx="3" ixy="0" ixz="0" iyy="148.79999999999998" iyz="0" izz="148.79999999999998"/>
    </inertial>
    <collision>
      <!-- capsule from [0, 0, 0] to [2.4, 0, 0]: URDF capsules lie along local z -->
      <origin xyz="1.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.07" length="2.4"/></geometry>
    </collision>
    <compound:point name="tip" xyz="2.4 0 0"/>
  </link>

  <joint name="slewing" type="revolute" compound:coordinate="slew">
    <origin xyz="0 0 1.2"/>
    <parent link="ground"/>
    <child link="column"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="22918.31180523293" velocity="3.141592653589793"/>  <!-- effort p_max V_g / 2 pi, velocity 2 pi Q_max / V_g -->
  </joint>

  <joint name="boom_foot" type="continuous" compound:coordinate="boom_angle">
    <origin xyz="0.25 0 2"/>
    <parent link="column"/>
    <child link="boom"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <joint name="rocker_pin" type="continuous" compound:coordinate="rocker_angle">
    <origin xyz="3.55 0 0.3"/>
    <parent link="boom"/>
    <child link="rocker"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <joint name="knuckle" type="continuous" compound:coordinate="jib_angle">
    <origin xyz="4 0 0"/>  <!-- [boom_length, 0, 0] -->
    <parent link="boom"/>
    <child link="jib"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <joint name="telescope" type="prismatic" compound:coordinate="extension">
    <origin xyz="0.9 0 0"/>
    <parent link="jib"/>
    <child link="extension"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.05" upper="1.6" effort="92362.82401553993" velocity="0.7795344151439771"/>  <!-- effort p_max A_cap, velocity Q_max / A_cap -->
  </joint>

  <compound:actuator name="boom_cylinder" type="linear" coordinate="boom_cyl" lower="1.4" upper="2.25">
    <compound:from link="column" point="boom_cyl_base"/>
    <compound:to link="boom" point="boom_cyl_eye"/>
  </compound:actuator>
  <compound:actuator name="jib_cylinder" type="linear" coordinate="jib_cyl" lower="2.3" upper="2.55">
    <compound:from link="boom" point="jib_cyl_base"/>
    <compound:to link="rocker" point="link_eye"/>
  </compound:actuator>

  <!-- The jib link: a bar from the rocker's eye to the jib's heel. -->
  <compound:distance name="jib_link" length="link_length">
    <compound:a link="rocker" point="link_eye"/>
    <compound:b link="jib" point="heel"/>
  </compound:distance>

  <compound:coordinates order="slew boom_angle rocker_angle jib_angle extension boom_cyl jib_cyl"/>
  <compound:inputs coordinates="slew boom_cyl jib_cyl extension"/>

  <compound:output name="tip_x" link="extension" point="tip" component="x"/>
  <compound:output name="tip_y" link="extension" point="tip" component="y"/>
  <compound:output name="tip_z" link="extension" point="tip" component="z"/>

  <!--
    Hydraulics of the class: 24 MPa system pressure, a 180 L/min load-sensing pump
    (3e-3 m^3/s); boom (lift) cylinder bore 125 mm, rod 70 mm; jib (folding)
    cylinder 110/60 mm; telescope cylinder 70/40 mm; slewing motor and gear 6 L per
    revolution of the column (about 23 kN m at 24 MPa).
  -->
  <compound:hydraulic coordinate="boom_cyl" bore="0.125" rod="0.07" pressure_limit="24.0e6" flow_limit="0.003"/>
  <compound:hydraulic coordinate="jib_cyl" bore="0.11" rod="0.06" pressure_limit="24.0e6" flow_limit="0.003"/>
  <compound:hydraulic coordinate="extension" bore="0.07" rod="0.04" pressure_limit="24.0e6" flow_limit="0.003"/>
  <compound:hydraulic coordinate="slew" displacement="0.006" pressure_limit="24.0e6" flow_limit="0.003"/>

  <!-- q0 -->
  <compound:initial coordinate="slew" value="0"/>
  <compound:initial coordinate="boom_angle" value="0.6"/>
  <compound:initial coordinate="rocker_angle" value="1"/>
  <compound:initial coordinate="jib_angle" value="-1.9"/>
  <compound:initial coordinate="extension" value="0.5"/>
  <compound:initial coordinate="boom_cyl" value="1.959873303372"/>
  <compound:initial coordinate="jib_cyl" value="2.415599049416"/>
</robot>
