<?xml version="1.0"?>
<!-- The inverse-dynamics tests' tree (tests/dynamics.rs): tilted axes, a prismatic joint, a mimic joint, a fixed joint with a turned origin, full inertia tensors, a massless link. -->
<robot name="tree">
  <link name="base"><inertial><origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="3"/>
    <inertia ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04" iyz="0.003" izz="0.03"/></inertial></link>
  <link name="a"><inertial><origin xyz="0 0.1 -0.2"/><mass value="1.5"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.01" iyz="-0.002" izz="0.015"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.05 0 -0.1" rpy="0.4 0 -0.2"/><mass value="0.8"/>
    <inertia ixx="0.004" ixy="0" ixz="0.0005" iyy="0.006" iyz="0" izz="0.003"/></inertial></link>
  <link name="slider"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial></link>
  <link name="frame"/>
  <link name="tip"><inertial><origin xyz="0.02 0.01 0"/><mass value="0.3"/>
    <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0001"/></inertial></link>
  <link name="twin"><inertial><origin xyz="0 0 -0.1"/><mass value="0.7"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.001"/></inertial></link>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0.1 0.05 -0.1" rpy="0.2 -0.1 0.3"/><axis xyz="0.3 1 0.2"/>
    <limit lower="-2" upper="2" effort="50" velocity="5"/></joint>
  <joint name="jb" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="0 0.2 -0.3"/><axis xyz="1 0 0"/></joint>
  <joint name="js" type="prismatic"><parent link="b"/><child link="slider"/>
    <origin xyz="0.05 0 -0.1" rpy="0 0.3 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-0.1" upper="0.1" effort="100" velocity="1"/></joint>
  <joint name="jf" type="fixed"><parent link="slider"/><child link="frame"/>
    <origin xyz="0 0 0.1" rpy="0.5 0.2 -0.4"/></joint>
  <joint name="jt" type="revolute"><parent link="frame"/><child link="tip"/>
    <origin xyz="0.03 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="5" velocity="5"/></joint>
  <joint name="jm" type="revolute"><parent link="base"/><child link="twin"/>
    <origin xyz="-0.1 0 -0.1"/><axis xyz="0 1 0"/>
    <mimic joint="ja" multiplier="-0.7" offset="0.2"/>
    <limit lower="-2" upper="2" effort="50" velocity="5"/></joint>
</robot>
