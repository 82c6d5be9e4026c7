<?xml version="1.0"?>
<robot name="nan_origin">
  <link name="base"/>
  <link name="arm"/>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 nan 0.1" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
