<?xml version="1.0"?>
<!--
  rhomboid: the loopy robot of thesis figure 6.1, written as the tree of figure 6.2.

  Five revolute joints, all about +z (a planar robot in the xy plane of base):

    base -(joint1)-> bar1 -(joint2)-> bar2 -(fixed)-> closing_rhombus_1   (node 2)
     |                                 '-(joint5)-> bar5 -(fixed)-> finger
     '-(joint3)-> bar3 -(joint4)-> bar4 -(fixed)-> closing_rhombus_2     (node 2')

  Geometry at q = 0 (base frame, metres), a rhombus of side 1 m with a 60 degree angle:
    A = (0, 0)       joint1, on base          B = (1, 0)     joint3, on base
    C = (0.5, s)     joint2, tip of bar1      D = (1.5, s)   joint4, tip of bar3
    M = (1.0, s)     closing point, middle of the top side C-D; s = sqrt(3)/2 = 0.8660254
  bar1 = A->C and bar3 = B->D (1 m, at 60 degrees), bar2 = C->M and bar4 = D->M (0.5 m each,
  together the top side of the rhombus), base = A->B (the fixed bottom side).
  joint1 and joint3 are yawed by +pi/3, joint2 and joint4 by -pi/3, so bar2, bar4 and both
  closing frames are aligned with base at q = 0: closing_rhombus_1 (tip of bar2) and
  closing_rhombus_2 (tip of bar4) are both at (1.0, 0.8660254, 0) with identity orientation.

  The loop is closed when closing_rhombus_2 equals closing_rhombus_1 in position AND
  orientation (a location task plus an orientation task, chapter 6). In the plane that is
  3 equations on the 4 loop joints, and their Jacobian has rank 3 at q = 0, so the loop has
  exactly 1 degree of freedom (trace of the range projector = 3, rank defect 1). It is a
  parallelogram four-bar: for any angle a the closed configurations are

      joint2 = -a,  joint3 = a,  joint4 = -a   with joint1 = a

  (bar1 and bar3 stay parallel, the top side keeps its orientation and translates by
  (cos(pi/3 + a) - 0.5, sin(pi/3 + a) - s)). The family passes through q = 0 and is
  valid for every a within the limits. It meets the other closed families of this
  equal-sided linkage (the folded rhombus, with C on B or D on A) only at the flat,
  singular poses a = -pi/3 and a = 2pi/3, where the constraint Jacobian loses rank.

  joint5 is not part of the loop: it sits on bar2 at node 2 (point M) and swings bar5,
  0.5 m long, which at q = 0 points along +y, so finger is at (1.0, 1.3660254, 0).
  Limits: +-3.14159 rad on all five joints, effort 10 N m, velocity 2 rad/s.
  Units: metres, kilograms, radians.
-->
<robot name="rhomboid">

  <material name="base_grey"><color rgba="0.45 0.45 0.5 1"/></material>
  <material name="bar_blue"><color rgba="0.2 0.45 0.8 1"/></material>
  <material name="bar_teal"><color rgba="0.15 0.6 0.6 1"/></material>
  <material name="joint_orange"><color rgba="0.95 0.55 0.1 1"/></material>
  <material name="finger_red"><color rgba="0.85 0.15 0.15 1"/></material>

  <!-- fixed base: the bottom side A-B of the rhombus, pivots of joint1 (A) and joint3 (B) -->
  <link name="base">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.00133333" ixy="0" ixz="0" iyy="0.166933" iyz="0" izz="0.167733"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
      <material name="base_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.03"/></geometry>
      <material name="base_grey"/>
    </visual>
    <visual>
      <origin xyz="1 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.03"/></geometry>
      <material name="base_grey"/>
    </visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.08 0.04"/></geometry>
    </collision>
  </link>

  <!-- first branch: A -> C (bar1), C -> M (bar2), node 2 = closing_rhombus_1 at M -->
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="bar1"/>
    <origin xyz="0 0 0" rpy="0 0 1.0471975511966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="bar1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000166667" ixy="0" ixz="0" iyy="0.0416833" iyz="0" izz="0.0418167"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.06 0.02"/></geometry>
      <material name="bar_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.06 0.02"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="bar1"/>
    <child link="bar2"/>
    <origin xyz="1 0 0" rpy="0 0 -1.0471975511966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="bar2">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="0.00521667" iyz="0" izz="0.00528333"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.06 0.02"/></geometry>
      <material name="bar_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.06 0.02"/></geometry>
    </collision>
  </link>
  <joint name="closing_rhombus_1_joint" type="fixed">
    <parent link="bar2"/>
    <child link="closing_rhombus_1"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <!-- node 2: must coincide with closing_rhombus_2 (position and orientation) -->
  <link name="closing_rhombus_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- second branch: B -> D (bar3), D -> M (bar4), node 2' = closing_rhombus_2 at M -->
  <joint name="joint3" type="revolute">
    <parent link="base"/>
    <child link="bar3"/>
    <origin xyz="1 0 0" rpy="0 0 1.0471975511966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="bar3">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000166667" ixy="0" ixz="0" iyy="0.0416833" iyz="0" izz="0.0418167"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.06 0.02"/></geometry>
      <material name="bar_teal"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.06 0.02"/></geometry>
    </collision>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="bar3"/>
    <child link="bar4"/>
    <origin xyz="1 0 0" rpy="0 0 -1.0471975511966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="bar4">
    <inertial>
      <origin xyz="-0.25 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="8.33333e-05" ixy="0" ixz="0" iyy="0.00521667" iyz="0" izz="0.00528333"/>
    </inertial>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.06 0.02"/></geometry>
      <material name="bar_teal"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.06"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="-0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.06 0.02"/></geometry>
    </collision>
  </link>
  <joint name="closing_rhombus_2_joint" type="fixed">
    <parent link="bar4"/>
    <child link="closing_rhombus_2"/>
    <origin xyz="-0.5 0 0" rpy="0 0 0"/>
  </joint>
  <!-- node 2': must coincide with closing_rhombus_1 (position and orientation) -->
  <link name="closing_rhombus_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- joint5: outside the loop, on bar2 at node 2, swinging bar5 with the finger -->
  <joint name="joint5" type="revolute">
    <parent link="bar2"/>
    <child link="bar5"/>
    <origin xyz="0.5 0 0" rpy="0 0 1.5707963267949"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="2"/>
  </joint>
  <link name="bar5">
    <inertial>
      <origin xyz="0.25 0 0.03" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="6.04167e-05" ixy="0" ixz="0" iyy="0.00521667" iyz="0" izz="0.00526042"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.5 0.05 0.02"/></geometry>
      <material name="bar_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="joint_orange"/>
    </visual>
    <collision>
      <origin xyz="0.25 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.5 0.05 0.02"/></geometry>
    </collision>
  </link>
  <joint name="finger_joint" type="fixed">
    <parent link="bar5"/>
    <child link="finger"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="3e-05" ixy="0" ixz="0" iyy="3e-05" iyz="0" izz="3e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
      <material name="finger_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
    </collision>
  </link>

</robot>
