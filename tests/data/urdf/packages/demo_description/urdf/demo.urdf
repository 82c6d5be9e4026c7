<?xml version="1.0"?>
<!-- Every way a URDF can name a mesh, for the resolver's tests. -->
<robot name="demo">
  <material name="steel"><color rgba="0.5 0.55 0.6 1"/></material>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <!-- upper-case extension on disk, lower case here -->
    <visual name="body">
      <geometry><mesh filename="package://demo_description/meshes/body.stl"/></geometry>
      <material name="steel"/>
    </visual>
    <!-- empty package name: relative to the package roots, then the URDF's folder and up -->
    <visual name="tip">
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><mesh filename="package:///meshes/tip.stl" scale="-1 1 1"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="hand">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <!-- relative to the URDF's folder -->
    <visual><geometry><mesh filename="hand.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <!-- file:// with a path relative to the URDF's folder -->
    <visual><geometry><mesh filename="file://../meshes/tip.stl"/></geometry></visual>
    <visual><geometry><sphere radius="0.02"/></geometry></visual>
  </link>
  <link name="finger"/>
  <link name="thumb"/>
  <joint name="wrist" type="continuous">
    <origin xyz="0 0 0.3" rpy="0 0 1.5707963267948966"/>
    <parent link="base"/>
    <child link="hand"/>
    <axis xyz="0 0 2"/>
    <limit effort="5" velocity="3"/>
  </joint>
  <joint name="finger_joint" type="prismatic">
    <parent link="hand"/>
    <child link="finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.2"/>
  </joint>
  <joint name="thumb_joint" type="prismatic">
    <parent link="hand"/>
    <child link="thumb"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.2"/>
    <mimic joint="finger_joint" multiplier="1" offset="0.001"/>
  </joint>
</robot>
