<!-- A mimic joint (fj_b) written before the joint it follows (fj_a), as example-robot-data's
     tiago_pro.urdf has one: its loaded link order puts the mimic link first. -->
<robot name="grip">
<link name="base"><inertial><origin xyz="0 0 0.05"/><mass value="50"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="l1"><inertial><origin xyz="0 0 0.05"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
<link name="l2"><inertial><origin xyz="0 0 0.05"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
<link name="fb"><inertial><origin xyz="0 0 0.05"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="fj_b" type="revolute"><parent link="l2"/><child link="fb"/><origin xyz="0 0.05 0.1"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/><mimic joint="fj_a" multiplier="-1" offset="0"/></joint>
<link name="fa"><inertial><origin xyz="0 0 0.05"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="fj_a" type="revolute"><parent link="l2"/><child link="fa"/><origin xyz="0 -0.05 0.1"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>
