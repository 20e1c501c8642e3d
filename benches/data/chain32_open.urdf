<?xml version="1.0"?>
<robot name="chain32_open" xmlns:compound="https://compound.dev/urdf">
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
  </link>
  <link name="link17">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link18">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link19">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link20">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link21">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link22">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link23">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link24">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link25">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link26">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link27">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link28">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link29">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link30">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link31">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link32">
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
  <joint name="j17" type="revolute"><parent link="link16"/><child link="link17"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j18" type="revolute"><parent link="link17"/><child link="link18"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j19" type="revolute"><parent link="link18"/><child link="link19"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j20" type="revolute"><parent link="link19"/><child link="link20"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j21" type="revolute"><parent link="link20"/><child link="link21"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j22" type="revolute"><parent link="link21"/><child link="link22"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j23" type="revolute"><parent link="link22"/><child link="link23"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j24" type="revolute"><parent link="link23"/><child link="link24"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j25" type="revolute"><parent link="link24"/><child link="link25"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j26" type="revolute"><parent link="link25"/><child link="link26"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j27" type="revolute"><parent link="link26"/><child link="link27"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j28" type="revolute"><parent link="link27"/><child link="link28"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j29" type="revolute"><parent link="link28"/><child link="link29"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j30" type="revolute"><parent link="link29"/><child link="link30"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j31" type="revolute"><parent link="link30"/><child link="link31"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j32" type="revolute"><parent link="link31"/><child link="link32"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <compound:initial coordinate="j1" value="0.0"/>
  <compound:initial coordinate="j2" value="0.19039955476301776"/>
  <compound:initial coordinate="j3" value="0.19039955476301776"/>
  <compound:initial coordinate="j4" value="0.19039955476301776"/>
  <compound:initial coordinate="j5" value="0.19039955476301776"/>
  <compound:initial coordinate="j6" value="0.19039955476301776"/>
  <compound:initial coordinate="j7" value="0.19039955476301776"/>
  <compound:initial coordinate="j8" value="0.19039955476301776"/>
  <compound:initial coordinate="j9" value="0.19039955476301776"/>
  <compound:initial coordinate="j10" value="0.19039955476301776"/>
  <compound:initial coordinate="j11" value="0.19039955476301776"/>
  <compound:initial coordinate="j12" value="0.19039955476301776"/>
  <compound:initial coordinate="j13" value="0.19039955476301776"/>
  <compound:initial coordinate="j14" value="0.19039955476301776"/>
  <compound:initial coordinate="j15" value="0.19039955476301776"/>
  <compound:initial coordinate="j16" value="0.19039955476301776"/>
  <compound:initial coordinate="j17" value="0.19039955476301776"/>
  <compound:initial coordinate="j18" value="0.19039955476301776"/>
  <compound:initial coordinate="j19" value="0.19039955476301776"/>
  <compound:initial coordinate="j20" value="0.19039955476301776"/>
  <compound:initial coordinate="j21" value="0.19039955476301776"/>
  <compound:initial coordinate="j22" value="0.19039955476301776"/>
  <compound:initial coordinate="j23" value="0.19039955476301776"/>
  <compound:initial coordinate="j24" value="0.19039955476301776"/>
  <compound:initial coordinate="j25" value="0.19039955476301776"/>
  <compound:initial coordinate="j26" value="0.19039955476301776"/>
  <compound:initial coordinate="j27" value="0.19039955476301776"/>
  <compound:initial coordinate="j28" value="0.19039955476301776"/>
  <compound:initial coordinate="j29" value="0.19039955476301776"/>
  <compound:initial coordinate="j30" value="0.19039955476301776"/>
  <compound:initial coordinate="j31" value="0.19039955476301776"/>
  <compound:initial coordinate="j32" value="0.19039955476301776"/>
</robot>
