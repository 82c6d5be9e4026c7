<?xml version="1.0"?>
<robot name="planar">
  <link name="ground"/>
  <link name="puck"/>
  <joint name="slide" type="planar">
    <parent link="ground"/>
    <child link="puck"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
