<?xml version="1.0"?>
<!--
  arm6: a 6-DoF industrial-style arm (shoulder, elbow, spherical wrist), about 20 kg.

    base_link -joint1-> link1 -joint2-> link2 -joint3-> link3 -joint4-> link4
              -joint5-> link5 -joint6-> link6 -(fixed)-> tool0

  Axes (all joint origins have identity rotation, so every axis is given in base_link at q = 0):
    joint1 z (base yaw)        at z = 0.100
    joint2 y (shoulder pitch)  at z = 0.300                      positive tilts the upper arm to +x
    joint3 y (elbow)           at z = 0.725 (upper arm 0.425 m)  positive turns the forearm down
    joint4 x (forearm roll)    0.090 m in front of the elbow
    joint5 y (wrist pitch)     at the wrist centre, 0.390 m in front of the elbow
    joint6 x (flange roll)     0.050 m in front of the wrist centre (same axis line as joint4)
    tool0: 0.085 m in front of the wrist centre, z axis along the flange normal (+x at q = 0).
  Axes of joints 4, 5 and 6 meet in the wrist centre (a spherical wrist).
  Zero pose: upper arm vertical, forearm horizontal along +x, tool0 at (0.475, 0, 0.725)
  in base_link. Reach (shoulder to flange, stretched) = 0.425 + 0.390 + 0.085 = 0.9 m.
  The zero pose is a wrist singularity (joint4 and joint6 aligned), as on most arms.
  Units: metres, kilograms, radians, N m, rad/s.
-->
<robot name="arm6">

  <material name="base_grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <material name="arm_light"><color rgba="0.82 0.84 0.86 1"/></material>
  <material name="joint_blue"><color rgba="0.15 0.35 0.65 1"/></material>
  <material name="flange_dark"><color rgba="0.15 0.15 0.15 1"/></material>

  <!-- base_link: the pedestal, 0.1 m high -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.01095" ixy="0" ixz="0" iyy="0.01095" iyz="0" izz="0.0144"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
      <material name="base_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="150" velocity="2"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="3.9"/>
      <inertia ixx="0.0171194" ixy="0" ixz="0" iyy="0.0171194" iyz="0" izz="0.00823875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
      <material name="arm_light"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.2" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.07" length="0.16"/></geometry>
      <material name="joint_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" effort="150" velocity="2"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0779271" ixy="0" ixz="0" iyy="0.0779271" iyz="0" izz="0.00533333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.425"/></geometry>
      <material name="arm_light"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.425" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
      <material name="joint_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.425"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.618" upper="2.618" effort="80" velocity="2.5"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.00204167" ixy="0" ixz="0" iyy="0.00270833" iyz="0" izz="0.00270833"/>
    </inertial>
    <visual>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.07 0.07"/></geometry>
      <material name="arm_light"/>
    </visual>
    <collision>
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.07 0.07"/></geometry>
    </collision>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.09 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="28" velocity="3"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.002025" ixy="0" ixz="0" iyy="0.0160125" iyz="0" izz="0.0160125"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
      <material name="arm_light"/>
    </visual>
    <visual>
      <origin xyz="0.3 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.048" length="0.1"/></geometry>
      <material name="joint_blue"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" effort="28" velocity="3"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00104" ixy="0" ixz="0" iyy="0.000790833" iyz="0" izz="0.000790833"/>
    </inertial>
    <visual>
      <origin xyz="0.025 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="arm_light"/>
    </visual>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="28" velocity="3"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.0175 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00049" ixy="0" ixz="0" iyy="0.000326667" iyz="0" izz="0.000326667"/>
    </inertial>
    <visual>
      <origin xyz="0.0175 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.035" length="0.035"/></geometry>
      <material name="flange_dark"/>
    </visual>
    <collision>
      <origin xyz="0.0175 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.035" length="0.035"/></geometry>
    </collision>
  </link>

  <!-- tool0: the tool flange frame, z out of the flange -->
  <joint name="tool0_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0.035 0 0" rpy="0 1.5707963267949 0"/>
  </joint>
  <link name="tool0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

</robot>
