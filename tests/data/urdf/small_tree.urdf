<?xml version="1.0"?>
<!-- A small test tree written for symgen's tests: a base with a fixed payload, a
     two-joint arm (revolute about an oblique axis, continuous) ending in a fixed tool
     frame, and a prismatic slide carrying a mimic finger. Inertial frames are rotated and
     offset; one link has a mesh that does not exist (meshes must not be needed). -->
<robot name="small_tree">
  <link name="base">
    <inertial>
      <origin xyz="0.1 0.0 -0.05" rpy="0.1 0.2 0.3"/>
      <mass value="200.0"/>
      <inertia ixx="20.0" iyy="22.0" izz="25.0" ixy="0.3" ixz="-0.2" iyz="0.1"/>
    </inertial>
    <visual><geometry><mesh filename="package://no_such_package/meshes/base.stl"/></geometry></visual>
  </link>
  <link name="payload">
    <inertial>
      <origin xyz="0.0 0.1 0.0" rpy="0 0 0.5"/>
      <mass value="20.0"/>
      <inertia ixx="1.0" iyy="1.2" izz="1.5" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="payload_mount" type="fixed">
    <parent link="base"/>
    <child link="payload"/>
    <origin xyz="-0.4 0.2 0.3" rpy="0.3 -0.1 0.2"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.2 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.05" iyy="0.05" izz="0.01" ixy="0.001" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0.5 0.0 0.4" rpy="0 0.3 0"/>
    <axis xyz="0.3 0.4 1.2"/>
    <limit lower="-2.5" upper="2.5" velocity="0.5" effort="10"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.1 0.0 0.1" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" iyy="0.03" izz="0.02" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.0 0.0 0.4" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.8" effort="5"/>
  </joint>
  <link name="tool"/>
  <joint name="tool_frame" type="fixed">
    <parent link="fore"/>
    <child link="tool"/>
    <origin xyz="0.3 0.0 0.05" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="slider">
    <inertial>
      <mass value="1.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="slider"/>
    <origin xyz="-0.5 0.0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="0.3" velocity="0.1" effort="50"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin xyz="0.0 0.0 0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.0005" ixy="0.0" ixz="0.0" iyz="0.0"/>
    </inertial>
  </link>
  <joint name="finger_joint" type="revolute">
    <parent link="slider"/>
    <child link="finger"/>
    <origin xyz="0.0 0.1 0.0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" velocity="1.0" effort="1"/>
    <mimic joint="shoulder" multiplier="-0.5" offset="0.1"/>
  </joint>
</robot>
