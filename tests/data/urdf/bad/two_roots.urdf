<?xml version="1.0"?>
<robot name="two_roots">
  <link name="base"/>
  <link name="arm"/>
  <link name="stray"/>
  <joint name="shoulder" type="fixed">
    <parent link="base"/>
    <child link="arm"/>
  </joint>
</robot>
