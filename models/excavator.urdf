<?xml version="1.0"?>
<!--
  Generated from models/excavator.yaml by models/tools/yaml_to_urdf.py: edit the YAML
  and regenerate. The same machine in URDF with compound: extension elements
  (docs/urdf.md); tests/machines_urdf.rs checks that both compile to the same
  model. The YAML's comments follow.

  A spatial 20 t class hydraulic excavator: undercarriage, upper structure on a
  swing bearing (revolute about the vertical axis, driven by a hydraulic swing
  motor), boom, arm and bucket driven by three cylinders whose lengths are
  coordinates, and the bucket's four-bar linkage (rocker and link between arm and
  bucket) as a closed loop, as on real machines.
  k = 8 coordinates, n = 4 inputs (swing, three cylinder lengths),
  m = 4 outputs (bucket tip x, y, z and the bucket angle): n - m = 0.
  models/excavator_tip.yaml is the same machine with the tip position only as
  outputs (n - m = 1: the self-motion moves the bucket angle with the tip fixed).

  Dimensions and masses: the class of 20-22 t crawler excavators with a 5.7 m
  mono boom, a 2.9 m arm and a 1 m^3 bucket (manufacturers' data sheets of this
  class give operating weights 20-22 t, boom 5.7 m, arm 2.9 m, maximum digging reach
  about 9.9 m, counterweight about 3.8 t). Link masses are engineering estimates
  of that class: boom 1.8 t, arm 0.9 t, bucket 0.75 t, upper structure with
  counterweight 9 t, undercarriage 8 t. The boom is idealised as straight; the
  cylinder eyes are placed so that the strokes (about 1.05 m) give the usual
  boom, arm and bucket ranges. Inertias: slender rods and boxes, m L^2 / 12.
  The link of the bucket four-bar is a massless bar (a distance constraint); the
  cylinders are massless (docs/format.md §8).

  Frames: world z up, gravity -z; the upper structure's x axis points forward
  along the boom. Boom, arm, rocker and bucket rotate about -y of their parent's
  frame (positive = raising in the boom plane) and their x axes run along them.
  q0: boom 0.7 rad up, arm -2.1 rad and bucket -0.5 rad relative to their parents,
  rocker 1.2 rad; cylinder lengths and the link length are the distances at q0
  (computed to 12 digits), so q0 closes every loop.
-->
<robot name="excavator" xmlns:compound="https://compound.dev/urdf">

  <compound:parameter name="boom_length" value="5.7"/>
  <compound:parameter name="arm_length" value="2.9"/>
  <compound:parameter name="link_length" value="0.561982708681"/>
  <compound:gravity xyz="0 0 -9.81"/>

  <!-- The root link is the fixed ground. -->
  <link name="ground"/>

  <link name="undercarriage">
    <inertial>
      <origin xyz="0 0 0.45"/>
      <mass value="8000"/>
      <!-- ixx = 8000 * (3.2^2 + 0.9^2) / 12; iyy = 8000 * (4.5^2 + 0.9^2) / 12; izz = 8000 * (4.5^2 + 3.2^2) / 12 -->
      <inertia ixx="7366.666666666668" ixy="0" ixz="0" iyy="14040" iyz="0" izz="20326.666666666668"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.45"/>
      <geometry><box size="4.5 3.2 0.9"/></geometry>
    </collision>
  </link>

  <link name="upper">
    <inertial>
      <origin xyz="-0.6 0 0.7"/>
      <mass value="9000"/>
      <!-- ixx = 9000 * (2.8^2 + 1.4^2) / 12; iyy = 9000 * (4.5^2 + 1.4^2) / 12; izz = 9000 * (4.5^2 + 2.8^2) / 12 -->
      <inertia ixx="7349.999999999999" ixy="0" ixz="0" iyy="16657.5" iyz="0" izz="21067.5"/>
    </inertial>
    <collision>
      <origin xyz="-0.6 0 0.7"/>
      <geometry><box size="4.5 2.8 1.4"/></geometry>
    </collision>
    <compound:point name="boom_cyl_base" xyz="0.75 0 0.25"/>
  </link>

  <link name="boom">
    <inertial>
      <origin xyz="2.6 0 0.1"/>
      <mass value="1800"/>
      <!-- iyy = 1800 * boom_length^2 / 12; izz = 1800 * boom_length^2 / 12 -->
      <inertia ixx="78" ixy="0" ixz="0" iyy="4873.5" iyz="0" izz="4873.5"/>
    </inertial>
    <collision>
      <!-- capsule from [0, 0, 0] to [boom_length, 0, 0]: URDF capsules lie along local z -->
      <origin xyz="2.85 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.3" length="5.7"/></geometry>
    </collision>
    <compound:point name="boom_cyl_eye" xyz="2.3 0 -0.35"/>
    <compound:point name="arm_cyl_base" xyz="2.8 0 0.45"/>
  </link>

  <link name="arm">
    <inertial>
      <origin xyz="1.1 0 0"/>
      <mass value="900"/>
      <!-- iyy = 900 * 3.6^2 / 12; izz = 900 * 3.6^2 / 12 -->
      <inertia ixx="16" ixy="0" ixz="0" iyy="972" iyz="0" izz="972"/>
    </inertial>
    <collision>
      <!-- capsule from [-0.7, 0, -0.2] to [arm_length, 0, 0]: URDF capsules lie along local z -->
      <origin xyz="1.1 0 -0.1" rpy="0 1.5152978215491797 0"/>
      <geometry><capsule radius="0.2" length="3.6055512754639887"/></geometry>
    </collision>
    <compound:point name="arm_cyl_eye" xyz="-0.7 0 -0.2"/>
    <compound:point name="bucket_cyl_base" xyz="0.3 0 0.4"/>
  </link>

  <link name="rocker">
    <inertial>
      <origin xyz="0.3 0 0"/>
      <mass value="60"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="1.8" iyz="0" izz="1.8"/>
    </inertial>
    <collision>
      <!-- capsule from [0, 0, 0] to [0.6, 0, 0]: URDF capsules lie along local z -->
      <origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.06" length="0.6"/></geometry>
    </collision>
    <compound:point name="link_eye" xyz="0.6 0 0"/>
  </link>

  <link name="bucket">
    <inertial>
      <origin xyz="0.6 0 0.25"/>
      <mass value="750"/>
      <inertia ixx="160" ixy="0" ixz="0" iyy="130" iyz="0" izz="170"/>
    </inertial>
    <collision>
      <origin xyz="0.7 0 0.3"/>
      <geometry><box size="1.4 1.2 0.8"/></geometry>
    </collision>
    <compound:point name="link_pin" xyz="-0.1 0 0.42"/>
    <compound:point name="tip" xyz="1.45 0 0"/>
  </link>

  <joint name="track_frame" type="fixed">
    <parent link="ground"/>
    <child link="undercarriage"/>
  </joint>

  <joint name="swing_bearing" type="revolute" compound:coordinate="swing">
    <origin xyz="0 0 1"/>
    <parent link="undercarriage"/>
    <child link="upper"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="71301.41450516912" velocity="1.3351768777756619"/>  <!-- effort p_max V_g / 2 pi, velocity 2 pi Q_max / V_g -->
  </joint>

  <joint name="boom_foot" type="continuous" compound:coordinate="boom_angle">
    <origin xyz="0.15 0 1.05"/>
    <parent link="upper"/>
    <child link="boom"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <joint name="arm_pin" type="continuous" compound:coordinate="arm_angle">
    <origin xyz="5.7 0 0"/>  <!-- [boom_length, 0, 0] -->
    <parent link="boom"/>
    <child link="arm"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <joint name="rocker_pin" type="continuous" compound:coordinate="rocker_angle">
    <origin xyz="2.45 0 0.3"/>
    <parent link="arm"/>
    <child link="rocker"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <joint name="bucket_pin" type="continuous" compound:coordinate="bucket_angle">
    <origin xyz="2.9 0 0"/>  <!-- [arm_length, 0, 0] -->
    <parent link="arm"/>
    <child link="bucket"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <compound:actuator name="boom_cylinder" type="linear" coordinate="boom_cyl" lower="1.8" upper="2.85">
    <compound:from link="upper" point="boom_cyl_base"/>
    <compound:to link="boom" point="boom_cyl_eye"/>
  </compound:actuator>
  <compound:actuator name="arm_cylinder" type="linear" coordinate="arm_cyl" lower="2.4" upper="3.45">
    <compound:from link="boom" point="arm_cyl_base"/>
    <compound:to link="arm" point="arm_cyl_eye"/>
  </compound:actuator>
  <compound:actuator name="bucket_cylinder" type="linear" coordinate="bucket_cyl" lower="2.34" upper="2.68">
    <compound:from link="arm" point="bucket_cyl_base"/>
    <compound:to link="rocker" point="link_eye"/>
  </compound:actuator>

  <!-- The bucket link: a bar from the rocker's eye to the bucket's link pin. -->
  <compound:distance name="bucket_link" length="link_length">
    <compound:a link="rocker" point="link_eye"/>
    <compound:b link="bucket" point="link_pin"/>
  </compound:distance>

  <compound:coordinates order="swing boom_angle arm_angle rocker_angle bucket_angle boom_cyl arm_cyl bucket_cyl"/>
  <compound:inputs coordinates="swing boom_cyl arm_cyl bucket_cyl"/>

  <compound:output name="tip_x" link="bucket" point="tip" component="x"/>
  <compound:output name="tip_y" link="bucket" point="tip" component="y"/>
  <compound:output name="tip_z" link="bucket" point="tip" component="z"/>
  <compound:output name="bucket_angle" coordinate="bucket_angle"/>

  <!--
    Hydraulics of the class: main relief 34.3 MPa, two pumps of about 205 L/min
    (3.4e-3 m^3/s each, one per function here, except the boom: both pumps join
    on boom raise, "boom confluence", 6.8e-3 m^3/s); the two boom cylinders (bore 120 mm,
    rod 85 mm) as one of equal areas; arm 140/100 mm, bucket 120/85 mm; swing motor
    and reduction gear 16 L per revolution of the upper structure at 28 MPa
    (about 71 kN m of swing torque).
  -->
  <compound:hydraulic coordinate="boom_cyl" bore="0.12 * sqrt(2)" rod="0.085 * sqrt(2)" pressure_limit="34.3e6" flow_limit="0.0068"/>
  <compound:hydraulic coordinate="arm_cyl" bore="0.14" rod="0.1" pressure_limit="34.3e6" flow_limit="0.0034"/>
  <compound:hydraulic coordinate="bucket_cyl" bore="0.12" rod="0.085" pressure_limit="34.3e6" flow_limit="0.0034"/>
  <compound:hydraulic coordinate="swing" displacement="0.016" pressure_limit="28.0e6" flow_limit="0.0034"/>

  <!-- q0 -->
  <compound:initial coordinate="swing" value="0"/>
  <compound:initial coordinate="boom_angle" value="0.7"/>
  <compound:initial coordinate="arm_angle" value="-2.1"/>
  <compound:initial coordinate="rocker_angle" value="1.2"/>
  <compound:initial coordinate="bucket_angle" value="-0.5"/>
  <compound:initial coordinate="boom_cyl" value="2.44404860807"/>
  <compound:initial coordinate="arm_cyl" value="3.091303627848"/>
  <compound:initial coordinate="bucket_cyl" value="2.411542725359"/>
</robot>
