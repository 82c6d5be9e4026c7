<?xml version="1.0"?>
<!--
  planar3: the planar three-joint arm of the thesis (figures 3.1, 4.1, 5.1 and 7.2).

    base -(joint1)-> link1 -(joint2)-> link2 -(joint3)-> link3 -(fixed)-> finger

  Every joint is revolute about +z and every link is 1.0 m long along its own +x, so the
  whole arm moves in the xy plane of the base. At q = 0 the arm is stretched along +x:
  joint1 at (0,0,0), joint2 at (1,0,0), joint3 at (2,0,0) and the finger frame at (3,0,0),
  all expressed in the base frame with identity orientation. The finger is the small box
  that the thesis' tasks move (figure 3.1: "the box at the end of the kinematic chain").
  Limits: +-3.14159 rad on every joint, effort 10 N m, velocity 2 rad/s.
  Units: metres, kilograms, radians.
-->
<robot name="planar3">

  <material name="base_grey"><color rgba="0.45 0.45 0.5 1"/></material>
  <material name="link_blue"><color rgba="0.2 0.45 0.8 1"/></material>
  <material name="joint_orange"><color rgba="0.95 0.55 0.1 1"/></material>
  <material name="finger_red"><color rgba="0.85 0.15 0.15 1"/></material>

  <!-- fixed base: a pedestal disc under joint1 -->
  <link name="base">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00761667" ixy="0" ixz="0" iyy="0.00761667" iyz="0" izz="0.0144"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.05"/></geometry>
      <material name="base_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.05"/></geometry>
    </collision>
  </link>

  <!-- link1: a 1 m bar along +x, its joint housing at the origin -->
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000666667" ixy="0" ixz="0" iyy="0.0834667" iyz="0" izz="0.0838667"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
    </collision>
  </link>

  <!-- link2: a 1 m bar along +x, its joint housing at the origin -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000666667" ixy="0" ixz="0" iyy="0.0834667" iyz="0" izz="0.0838667"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
    </collision>
  </link>

  <!-- link3: a 1 m bar along +x, its joint housing at the origin -->
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000666667" ixy="0" ixz="0" iyy="0.0834667" iyz="0" izz="0.0838667"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
    </collision>
  </link>

  <!-- finger: the end effector, a small box exactly at the tip of link3 -->
  <joint name="finger_joint" type="fixed">
    <parent link="link3"/>
    <child link="finger"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.000106667" ixy="0" ixz="0" iyy="0.000106667" iyz="0" izz="0.000106667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.08"/></geometry>
      <material name="finger_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.08"/></geometry>
    </collision>
  </link>

</robot>
