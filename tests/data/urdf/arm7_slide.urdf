<?xml version="1.0"?>
<robot name="arm7">
  <link name="bus">
    <inertial>
      <origin xyz="0.05 -0.02 0.1" rpy="0.2 -0.1 0.4"/>
      <mass value="300.0"/>
      <inertia ixx="40.0" iyy="45.0" izz="50.0" ixy="1.0" ixz="-0.5" iyz="0.3"/>
    </inertial>
  </link>
  <link name="l1">
    <inertial>
      <origin xyz="0.0 0.0 0.1" rpy="0 0 0.3"/>
      <mass value="5.0"/>
      <inertia ixx="0.05" iyy="0.05" izz="0.02" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="bus"/><child link="l1"/>
    <origin xyz="0.6 0.1 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.0" effort="100"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.02 0.0 0.2" rpy="0.3 0.1 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.1" iyy="0.12" izz="0.03" ixy="0.002" ixz="0.0" iyz="0.001"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.0" effort="100"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.0 0.01 0.15" rpy="0 0.2 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.04" iyy="0.04" izz="0.01" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="j3_slide" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0.1 1"/>
    <limit lower="0.0" upper="0.3" velocity="0.1" effort="100"/>
  </joint>
  <link name="l4">
    <inertial>
      <origin xyz="0.1 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.01" iyy="0.03" izz="0.03" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.3" rpy="1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="1.0" effort="50"/>
  </joint>
  <link name="l5">
    <inertial>
      <origin xyz="0.15 0 0.0" rpy="0 0.5 0.5"/>
      <mass value="2.0"/>
      <inertia ixx="0.008" iyy="0.02" izz="0.02" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="j5_cont" type="continuous">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0.2 0 0" rpy="0 1.5707963 0"/>
    <axis xyz="1 0 0"/>
    <limit velocity="1.5" effort="50"/>
  </joint>
  <link name="l6">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" iyy="0.003" izz="0.003" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="j6" type="revolute">
    <parent link="l5"/><child link="l6"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.5" effort="20"/>
  </joint>
  <link name="l7">
    <inertial>
      <origin xyz="0.03 0.0 0.01" rpy="0.7 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" iyy="0.0015" izz="0.0015" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="j7" type="revolute">
    <parent link="l6"/><child link="l7"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.0" upper="3.0" velocity="2.0" effort="20"/>
  </joint>
  <link name="tool"/>
  <joint name="tool_fix" type="fixed">
    <parent link="l7"/><child link="tool"/>
    <origin xyz="0.12 0 0.02" rpy="0 1.5707963 0"/>
  </joint>
</robot>
