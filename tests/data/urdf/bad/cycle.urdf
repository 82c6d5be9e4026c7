<?xml version="1.0"?>
<robot name="cycle">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="base_to_a" type="fixed">
    <parent link="base"/>
    <child link="a"/>
  </joint>
  <joint name="b_to_base" type="fixed">
    <parent link="b"/>
    <child link="base"/>
  </joint>
  <joint name="a_to_b" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
</robot>
