<?xml version="1.0"?>
<robot name="chain64_open" xmlns:compound="https://compound.dev/urdf">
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
  </link>
  <link name="link33">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link34">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link35">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link36">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link37">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link38">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link39">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link40">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link41">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link42">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link43">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link44">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link45">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link46">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link47">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link48">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link49">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link50">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link51">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link52">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link53">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link54">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link55">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link56">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link57">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link58">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link59">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link60">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link61">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link62">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link63">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
  <link name="link64">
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
  <joint name="j33" type="revolute"><parent link="link32"/><child link="link33"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j34" type="revolute"><parent link="link33"/><child link="link34"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j35" type="revolute"><parent link="link34"/><child link="link35"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j36" type="revolute"><parent link="link35"/><child link="link36"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j37" type="revolute"><parent link="link36"/><child link="link37"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j38" type="revolute"><parent link="link37"/><child link="link38"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j39" type="revolute"><parent link="link38"/><child link="link39"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j40" type="revolute"><parent link="link39"/><child link="link40"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j41" type="revolute"><parent link="link40"/><child link="link41"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j42" type="revolute"><parent link="link41"/><child link="link42"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j43" type="revolute"><parent link="link42"/><child link="link43"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j44" type="revolute"><parent link="link43"/><child link="link44"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j45" type="revolute"><parent link="link44"/><child link="link45"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j46" type="revolute"><parent link="link45"/><child link="link46"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j47" type="revolute"><parent link="link46"/><child link="link47"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j48" type="revolute"><parent link="link47"/><child link="link48"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j49" type="revolute"><parent link="link48"/><child link="link49"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j50" type="revolute"><parent link="link49"/><child link="link50"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j51" type="revolute"><parent link="link50"/><child link="link51"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j52" type="revolute"><parent link="link51"/><child link="link52"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j53" type="revolute"><parent link="link52"/><child link="link53"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j54" type="revolute"><parent link="link53"/><child link="link54"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j55" type="revolute"><parent link="link54"/><child link="link55"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j56" type="revolute"><parent link="link55"/><child link="link56"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j57" type="revolute"><parent link="link56"/><child link="link57"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j58" type="revolute"><parent link="link57"/><child link="link58"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j59" type="revolute"><parent link="link58"/><child link="link59"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j60" type="revolute"><parent link="link59"/><child link="link60"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j61" type="revolute"><parent link="link60"/><child link="link61"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j62" type="revolute"><parent link="link61"/><child link="link62"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j63" type="revolute"><parent link="link62"/><child link="link63"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <joint name="j64" type="revolute"><parent link="link63"/><child link="link64"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" effort="100" velocity="100"/></joint>
  <compound:initial coordinate="j1" value="0.0"/>
  <compound:initial coordinate="j2" value="0.0966643893412244"/>
  <compound:initial coordinate="j3" value="0.0966643893412244"/>
  <compound:initial coordinate="j4" value="0.0966643893412244"/>
  <compound:initial coordinate="j5" value="0.0966643893412244"/>
  <compound:initial coordinate="j6" value="0.0966643893412244"/>
  <compound:initial coordinate="j7" value="0.0966643893412244"/>
  <compound:initial coordinate="j8" value="0.0966643893412244"/>
  <compound:initial coordinate="j9" value="0.0966643893412244"/>
  <compound:initial coordinate="j10" value="0.0966643893412244"/>
  <compound:initial coordinate="j11" value="0.0966643893412244"/>
  <compound:initial coordinate="j12" value="0.0966643893412244"/>
  <compound:initial coordinate="j13" value="0.0966643893412244"/>
  <compound:initial coordinate="j14" value="0.0966643893412244"/>
  <compound:initial coordinate="j15" value="0.0966643893412244"/>
  <compound:initial coordinate="j16" value="0.0966643893412244"/>
  <compound:initial coordinate="j17" value="0.0966643893412244"/>
  <compound:initial coordinate="j18" value="0.0966643893412244"/>
  <compound:initial coordinate="j19" value="0.0966643893412244"/>
  <compound:initial coordinate="j20" value="0.0966643893412244"/>
  <compound:initial coordinate="j21" value="0.0966643893412244"/>
  <compound:initial coordinate="j22" value="0.0966643893412244"/>
  <compound:initial coordinate="j23" value="0.0966643893412244"/>
  <compound:initial coordinate="j24" value="0.0966643893412244"/>
  <compound:initial coordinate="j25" value="0.0966643893412244"/>
  <compound:initial coordinate="j26" value="0.0966643893412244"/>
  <compound:initial coordinate="j27" value="0.0966643893412244"/>
  <compound:initial coordinate="j28" value="0.0966643893412244"/>
  <compound:initial coordinate="j29" value="0.0966643893412244"/>
  <compound:initial coordinate="j30" value="0.0966643893412244"/>
  <compound:initial coordinate="j31" value="0.0966643893412244"/>
  <compound:initial coordinate="j32" value="0.0966643893412244"/>
  <compound:initial coordinate="j33" value="0.0966643893412244"/>
  <compound:initial coordinate="j34" value="0.0966643893412244"/>
  <compound:initial coordinate="j35" value="0.0966643893412244"/>
  <compound:initial coordinate="j36" value="0.0966643893412244"/>
  <compound:initial coordinate="j37" value="0.0966643893412244"/>
  <compound:initial coordinate="j38" value="0.0966643893412244"/>
  <compound:initial coordinate="j39" value="0.0966643893412244"/>
  <compound:initial coordinate="j40" value="0.0966643893412244"/>
  <compound:initial coordinate="j41" value="0.0966643893412244"/>
  <compound:initial coordinate="j42" value="0.0966643893412244"/>
  <compound:initial coordinate="j43" value="0.0966643893412244"/>
  <compound:initial coordinate="j44" value="0.0966643893412244"/>
  <compound:initial coordinate="j45" value="0.0966643893412244"/>
  <compound:initial coordinate="j46" value="0.0966643893412244"/>
  <compound:initial coordinate="j47" value="0.0966643893412244"/>
  <compound:initial coordinate="j48" value="0.0966643893412244"/>
  <compound:initial coordinate="j49" value="0.0966643893412244"/>
  <compound:initial coordinate="j50" value="0.0966643893412244"/>
  <compound:initial coordinate="j51" value="0.0966643893412244"/>
  <compound:initial coordinate="j52" value="0.0966643893412244"/>
  <compound:initial coordinate="j53" value="0.0966643893412244"/>
  <compound:initial coordinate="j54" value="0.0966643893412244"/>
  <compound:initial coordinate="j55" value="0.0966643893412244"/>
  <compound:initial coordinate="j56" value="0.0966643893412244"/>
  <compound:initial coordinate="j57" value="0.0966643893412244"/>
  <compound:initial coordinate="j58" value="0.0966643893412244"/>
  <compound:initial coordinate="j59" value="0.0966643893412244"/>
  <compound:initial coordinate="j60" value="0.0966643893412244"/>
  <compound:initial coordinate="j61" value="0.0966643893412244"/>
  <compound:initial coordinate="j62" value="0.0966643893412244"/>
  <compound:initial coordinate="j63" value="0.0966643893412244"/>
  <compound:initial coordinate="j64" value="0.0966643893412244"/>
</robot>
