<?xml version="1.0"?>
<!-- a four-bar whose second closing frame was lost: closing_bar_1 has no closing_bar_2 -->
<robot name="unpaired_closing">
  <link name="base"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="left"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="closing_bar_1"/>
  <joint name="left_joint" type="revolute">
    <parent link="base"/><child link="left"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="left_closing" type="fixed">
    <parent link="left"/><child link="closing_bar_1"/><origin xyz="0 0 0.3"/>
  </joint>
</robot>
