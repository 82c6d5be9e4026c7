<?xml version="1.0"?>
<robot name="mimic_missing">
  <link name="base"/>
  <link name="finger"/>
  <joint name="finger_joint" type="prismatic">
    <parent link="base"/>
    <child link="finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.2"/>
    <mimic joint="thumb_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
