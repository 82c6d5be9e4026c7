<?xml version="1.0"?>
<!--
  two_arms: the planar robot with two arms of thesis figure 2.4.

    node 1  base (fixed)
    node 2  trunk      <- trunk_joint, revolute about +z at the origin of base
    node 3  arm_left   <- left_joint,  revolute about +z, on the trunk behind its rotation
    node 4  arm_right  <- right_joint, revolute about +z, on the trunk behind its rotation
            finger_left  (fixed, tip of arm_left)
            finger_right (fixed, tip of arm_right)

  Offsets (extrinsic transforms, in the parent frame):
    base  -> trunk      (0, 0, 0)
    trunk -> arm_left   (0.5,  0.5, 0), yaw +pi/4
    trunk -> arm_right  (0.5, -0.5, 0), yaw -pi/4
    arm   -> finger     (1, 0, 0): each arm is 1.0 m long along its own +x.
  So at q = 0 the arms fork like a Y: finger_left at (0.5 + sqrt(1/2), 0.5 + sqrt(1/2), 0)
  = (1.2071068, 1.2071068, 0) and finger_right at (1.2071068, -1.2071068, 0) in the base frame.
  As in equation (2.6), trunk_joint does not change the transform between the two arms.
  Limits: +-3.14159 rad, effort 10 N m, velocity 2 rad/s. Units: metres, kilograms, radians.
-->
<robot name="two_arms">

  <material name="base_grey"><color rgba="0.45 0.45 0.5 1"/></material>
  <material name="trunk_green"><color rgba="0.3 0.65 0.35 1"/></material>
  <material name="link_blue"><color rgba="0.2 0.45 0.8 1"/></material>
  <material name="joint_orange"><color rgba="0.95 0.55 0.1 1"/></material>
  <material name="finger_red"><color rgba="0.85 0.15 0.15 1"/></material>

  <!-- node 1: fixed base, a square plate under the trunk joint -->
  <link name="base">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.0154167" ixy="0" ixz="0" iyy="0.0154167" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.05"/></geometry>
      <material name="base_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.05"/></geometry>
    </collision>
  </link>

  <!-- node 2: trunk, a bar along +x ending in a cross bar that carries both shoulders -->
  <joint name="trunk_joint" type="revolute">
    <parent link="base"/>
    <child link="trunk"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="trunk">
    <inertial>
      <origin xyz="0.35 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00145" ixy="0" ixz="0" iyy="0.03145" iyz="0" izz="0.0325"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.1 0.04"/></geometry>
      <material name="trunk_green"/>
    </visual>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 1.08 0.04"/></geometry>
      <material name="trunk_green"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.1 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 1.08 0.04"/></geometry>
    </collision>
  </link>

  <!-- node 3: arm_left, 1 m along its own +x, and its fingertip frame -->
  <joint name="left_joint" type="revolute">
    <parent link="trunk"/>
    <child link="arm_left"/>
    <origin xyz="0.5 0.5 0" rpy="0 0 0.785398163397448"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="arm_left">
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
  <joint name="finger_left_joint" type="fixed">
    <parent link="arm_left"/>
    <child link="finger_left"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="finger_left">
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

  <!-- node 4: arm_right, 1 m along its own +x, and its fingertip frame -->
  <joint name="right_joint" type="revolute">
    <parent link="trunk"/>
    <child link="arm_right"/>
    <origin xyz="0.5 -0.5 0" rpy="0 0 -0.785398163397448"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="arm_right">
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
  <joint name="finger_right_joint" type="fixed">
    <parent link="arm_right"/>
    <child link="finger_right"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="finger_right">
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
