<?xml version="1.0"?>
<!-- geometry everywhere, <inertial> only on the forearm; the tool frame has no geometry (no warning for it) -->
<robot name="missing_inertials">
  <link name="base"><visual><geometry><box size="0.2 0.2 0.1"/></geometry></visual></link>
  <link name="upper_arm"><collision><geometry><cylinder radius="0.03" length="0.3"/></geometry></collision></link>
  <link name="forearm"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><visual><geometry><box size="0.05 0.05 0.3"/></geometry></visual></link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper_arm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="tool_frame" type="fixed">
    <parent link="forearm"/><child link="tool"/><origin xyz="0 0 0.3"/>
  </joint>
</robot>
