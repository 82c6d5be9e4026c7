<?xml version="1.0"?>
<robot name="empty_origin">
  <link name="base"/>
  <link name="arm"/>
  <joint name="elbow" type="fixed">
    <origin xyz="" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="arm"/>
  </joint>
</robot>
