<?xml version="1.0"?>
<!-- A mesh and its mirror image: box_binary.stl (a 0.1 m cube at x in [0.05, 0.15]) drawn as is
     on link "original" and with scale="-1 1 1" on link "mirrored", which puts it at
     x in [-0.15, -0.05] with its triangles wound clockwise. Both should look the same: lit outside. -->
<robot name="mirrored">
  <material name="orange"><color rgba="0.9 0.5 0.1 1"/></material>
  <link name="original">
    <visual>
      <geometry><mesh filename="box_binary.stl" scale="1 1 1"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <joint name="mirror_joint" type="fixed">
    <parent link="original"/>
    <child link="mirrored"/>
  </joint>
  <link name="mirrored">
    <visual>
      <geometry><mesh filename="box_binary.stl" scale="-1 1 1"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
