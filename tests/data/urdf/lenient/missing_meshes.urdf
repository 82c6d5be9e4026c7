<?xml version="1.0"?>
<!-- three meshes that do not resolve: an unknown package, a known package without the file, a plain path -->
<robot name="missing_meshes">
  <link name="base"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><visual><geometry><mesh filename="package://nowhere_description/meshes/base.stl"/></geometry></visual></link>
  <link name="arm"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><visual><geometry><mesh filename="package://demo_description/meshes/absent.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/arm_collision.stl"/></geometry></collision></link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
