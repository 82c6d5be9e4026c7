<?xml version="1.0"?>
<!-- a closed-loop mechanism's passive joints: effort and velocity only, no lower/upper -->
<robot name="limit_without_bounds">
  <link name="base"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="crank"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="slider"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="crank_joint" type="revolute">
    <parent link="base"/><child link="crank"/><axis xyz="0 0 1"/>
    <limit effort="5" velocity="2"/>
  </joint>
  <joint name="slider_joint" type="prismatic">
    <parent link="crank"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="5" velocity="0.5"/>
  </joint>
</robot>
