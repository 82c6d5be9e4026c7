<?xml version="1.0"?>
<!--
  arm7: a 7-DoF redundant arm with a spherical shoulder and a spherical wrist (the
  kinematics of a KUKA iiwa) and joint limits taken from the Franka Panda.

    base_link -joint1-> link1 -joint2-> link2 -joint3-> link3 -joint4-> link4
              -joint5-> link5 -joint6-> link6 -joint7-> link7 -(fixed)-> tool0

  Axes (joint origins have identity rotation, so axes are given in base_link at q = 0):
    joint1 z, joint2 y, joint3 z   meet in the shoulder centre at z = 0.333
    joint4 -y                      the elbow, 0.400 m above the shoulder centre
    joint5 z, joint6 y, joint7 z   meet in the wrist centre, 0.350 m above the elbow
    tool0: 0.107 m above the wrist centre, identity orientation (z out of the flange).
  Zero pose: stretched straight up, tool0 at (0, 0, 1.19) in base_link (a singular pose:
  joints 1, 3, 5 and 7 are aligned). Reach (shoulder centre to flange) = 0.857 m.
  Signs: positive joint2 leans the upper arm to +x; negative joint4 folds the forearm to +x
  (as on the Panda, whose joint4 only folds one way); positive joint6 tilts the flange to +x.
  A comfortable "ready" pose: q = (0, 0.3, 0, -2.0, 0, 0.84, 0), flange pointing down.
  Limits are the Panda's, except joint4's upper limit, raised from -0.0698 to +0.0698
  so that the stretched zero pose lies inside the limits. Effort 87 / 12 N m and velocity
  2.175 / 2.61 rad/s for joints 1-4 / 5-7, as on the Panda. Units: metres, kilograms, radians.
-->
<robot name="arm7">

  <material name="base_grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <material name="arm_white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="joint_dark"><color rgba="0.2 0.2 0.22 1"/></material>
  <material name="flange_orange"><color rgba="0.95 0.45 0.1 1"/></material>

  <!-- base_link: the pedestal, 0.1 m high -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0114333" ixy="0" ixz="0" iyy="0.0114333" iyz="0" izz="0.0162"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.1"/></geometry>
      <material name="base_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.016741" ixy="0" ixz="0" iyy="0.016741" iyz="0" izz="0.0063375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1165" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.233"/></geometry>
      <material name="arm_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.233" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1165" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.233"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.233" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0122688" ixy="0" ixz="0" iyy="0.0122688" iyz="0" izz="0.0045375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.2"/></geometry>
      <material name="arm_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.010224" ixy="0" ixz="0" iyy="0.010224" iyz="0" izz="0.00378125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.2"/></geometry>
      <material name="arm_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.2" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.0718" upper="0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.00625" ixy="0" ixz="0" iyy="0.00625" iyz="0" izz="0.003125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.15"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00791667" ixy="0" ixz="0" iyy="0.00791667" iyz="0" izz="0.0025"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.2"/></geometry>
      <material name="arm_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.2" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.052" length="0.11"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00107188" ixy="0" ixz="0" iyy="0.00107188" iyz="0" izz="0.00151875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.05"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0 0 0.0285" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0005366" ixy="0" ixz="0" iyy="0.0005366" iyz="0" izz="0.00064"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0285" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.057"/></geometry>
      <material name="flange_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0285" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.057"/></geometry>
    </collision>
  </link>

  <!-- tool0: the tool flange frame, z out of the flange -->
  <joint name="tool0_joint" type="fixed">
    <parent link="link7"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.057" rpy="0 0 0"/>
  </joint>
  <link name="tool0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

</robot>
