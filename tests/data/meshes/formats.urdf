<?xml version="1.0"?>
<!-- One link per mesh format of generate.py, placed 0.4 m apart along y, plus a missing and an
     unreadable mesh (each must give a warning and a stand-in, never a failure). -->
<robot name="formats">
  <material name="blue"><color rgba="0.2 0.3 0.9 1"/></material>
  <link name="ascii_stl">
    <visual><geometry><mesh filename="box_ascii.STL"/></geometry><material name="blue"/></visual>
    <!-- several visuals per link -->
    <visual><origin xyz="0 0 0.1"/><geometry><sphere radius="0.03"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="j_mm" type="fixed"><parent link="ascii_stl"/><child link="millimetre_stl"/><origin xyz="0 0.4 0"/></joint>
  <link name="millimetre_stl">
    <visual><geometry><mesh filename="box_mm.stl" scale="0.001 0.001 0.001"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="j_obj" type="revolute"><parent link="millimetre_stl"/><child link="obj"/><origin xyz="0 0.4 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="obj">
    <!-- no URDF material: the .mtl colour shows -->
    <visual><geometry><mesh filename="box.obj"/></geometry></visual>
  </link>
  <joint name="j_zup" type="fixed"><parent link="obj"/><child link="dae_zup"/><origin xyz="0 0.4 0"/></joint>
  <link name="dae_zup">
    <visual><geometry><mesh filename="tall_zup.dae"/></geometry></visual>
  </link>
  <joint name="j_yup" type="fixed"><parent link="dae_zup"/><child link="dae_yup"/><origin xyz="0 0.4 0"/></joint>
  <link name="dae_yup">
    <visual><geometry><mesh filename="tall_yup.dae"/></geometry></visual>
  </link>
  <joint name="j_missing" type="fixed"><parent link="dae_yup"/><child link="missing"/><origin xyz="0 0.4 0"/></joint>
  <link name="missing">
    <visual><geometry><mesh filename="does_not_exist.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j_unreadable" type="fixed"><parent link="missing"/><child link="unreadable"/><origin xyz="0 0.4 0"/></joint>
  <link name="unreadable">
    <visual><geometry><mesh filename="not_a_mesh.stl"/></geometry></visual>
  </link>
</robot>
