<?xml version="1.0"?>
<!--
  Kid: Marionette's bundled kid-size humanoid (RoboCup kid-size style), built from primitives.
  About 0.6 m tall, about 5 kg, 20 revolute degrees of freedom. Root link: torso.

  Frames: x forward, y left, z up. Every joint origin has identity rotation, so at q = 0 all
  link frames are parallel to torso and each axis below is also its direction in torso.
  Zero pose: standing straight, arms hanging down, the soles 0.325 m below the torso origin.

    head   torso -head_yaw(z)-> neck -head_pitch(y)-> head; fixed frame camera in head
    arm    torso -shoulder_pitch(y)-> shoulder -shoulder_roll(x)-> upper_arm
                 -elbow(y)-> lower_arm; fixed frame hand at the fist
    leg    torso -hip_yaw(z)-> hip -hip_roll(x)-> hip2 -hip_pitch(y)-> upper_leg
                 -knee(y)-> lower_leg -ankle_pitch(y)-> ankle -ankle_roll(x)-> foot;
                 fixed frame sole on the bottom face of the foot, right under the ankle
    (each arm and leg link and joint name starts with l_ or r_)

  Mirror convention: the robot is symmetric about its xz plane and l_/r_ names differ only
  in the prefix. The same value on a mirrored pair gives the mirrored motion:
    pitch joints (shoulder_pitch, elbow, hip_pitch, knee, ankle_pitch) turn about +y on
      both sides (mirroring keeps a rotation about y);
    roll and yaw joints turn about +x / +z on the left and about -x / -z on the right
      (mirroring reverses rotations about x and z), so positive roll is outward on both
      sides (abduction: arm or leg away from the body) and positive yaw turns the toes out.
  Signs of the pitch joints (right-hand rule about +y): positive hip_pitch swings the leg
  backward, positive knee bends the shank backward (a human knee, 0 = straight),
  positive ankle_pitch lowers the toes, negative shoulder_pitch raises the arm forward,
  negative elbow bends the forearm forward (0 = straight), positive head_pitch looks down.
  A squat: hip_pitch = -a, knee = 2a, ankle_pitch = -a.
  Heights at q = 0 above the soles: ankles 0.04, knees 0.16, hip centres 0.28, torso origin
  0.325, shoulders 0.465, head top 0.5975 m. Ankles and soles at y = +-0.05 m.
  Frames without a body (camera, hands, soles) carry 1 g so that every link has an inertial.
  Units: metres, kilograms, radians, N m, rad/s.
-->
<robot name="kid">

  <material name="body_white"><color rgba="0.93 0.93 0.95 1"/></material>
  <material name="body_blue"><color rgba="0.12 0.35 0.75 1"/></material>
  <material name="joint_dark"><color rgba="0.18 0.18 0.2 1"/></material>
  <material name="foot_black"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="eye_white"><color rgba="1 1 1 1"/></material>
  <material name="eye_black"><color rgba="0.02 0.02 0.05 1"/></material>

  <!-- torso: electronics and battery (centre of mass 1 cm behind the torso origin) -->
  <link name="torso">
    <inertial>
      <origin xyz="-0.01 0 0.08" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0060125" ixy="0" ixz="0" iyy="0.0040625" iyz="0" izz="0.00445"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><box size="0.1 0.16 0.15"/></geometry>
      <material name="body_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.104 0.12 0.05"/></geometry>
      <material name="body_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><box size="0.1 0.16 0.15"/></geometry>
    </collision>
  </link>

  <!-- head: yaw, then pitch; camera between the eyes -->
  <joint name="head_yaw" type="revolute">
    <parent link="torso"/>
    <child link="neck"/>
    <origin xyz="0 0 0.165" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="1.5" velocity="6"/>
  </joint>
  <link name="neck">
    <inertial>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="5.41667e-06" ixy="0" ixz="0" iyy="5.41667e-06" iyz="0" izz="5.625e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.025"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.025"/></geometry>
    </collision>
  </link>
  <joint name="head_pitch" type="revolute">
    <parent link="neck"/>
    <child link="head"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1.2" effort="1.5" velocity="6"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.005 0 0.045" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000374792" ixy="0" ixz="0" iyy="0.000328125" iyz="0" izz="0.000374792"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><box size="0.075 0.085 0.075"/></geometry>
      <material name="body_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.012" length="0.09"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0.0385 0.02 0.05" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.013" length="0.006"/></geometry>
      <material name="eye_white"/>
    </visual>
    <visual>
      <origin xyz="0.042 0.02 0.05" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.006" length="0.004"/></geometry>
      <material name="eye_black"/>
    </visual>
    <visual>
      <origin xyz="0.0385 -0.02 0.05" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.013" length="0.006"/></geometry>
      <material name="eye_white"/>
    </visual>
    <visual>
      <origin xyz="0.042 -0.02 0.05" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.006" length="0.004"/></geometry>
      <material name="eye_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><box size="0.075 0.085 0.075"/></geometry>
    </collision>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="head"/>
    <child link="camera"/>
    <origin xyz="0.0375 0 0.05" rpy="0 0 0"/>
  </joint>
  <!-- camera: on the face between the eyes, x along the optical axis, z up -->
  <link name="camera">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- left arm -->
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder"/>
    <origin xyz="0 0.09 0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="3" velocity="6"/>
  </joint>
  <link name="l_shoulder">
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.04167e-05" ixy="0" ixz="0" iyy="1.33333e-05" iyz="0" izz="1.04167e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.04"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.04"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0.025 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="3" effort="3" velocity="6"/>
  </joint>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000145" ixy="0" ixz="0" iyy="0.000140313" iyz="0" izz="3.53125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.035 0.04 0.1"/></geometry>
      <material name="body_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.018" length="0.045"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.035 0.04 0.1"/></geometry>
    </collision>
  </link>
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_lower_arm"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0" effort="3" velocity="6"/>
  </joint>
  <link name="l_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.00011225" ixy="0" ixz="0" iyy="0.000109" iyz="0" izz="2.125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.035 0.1"/></geometry>
      <material name="body_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.016" length="0.045"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="body_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.035 0.1"/></geometry>
    </collision>
  </link>
  <joint name="l_hand_joint" type="fixed">
    <parent link="l_lower_arm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <!-- l_hand: centre of the fist, 0.2 m below the shoulder at q = 0 -->
  <link name="l_hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- right arm -->
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder"/>
    <origin xyz="0 -0.09 0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="3" velocity="6"/>
  </joint>
  <link name="r_shoulder">
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.04167e-05" ixy="0" ixz="0" iyy="1.33333e-05" iyz="0" izz="1.04167e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.04"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.04"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 -0.025 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.2" upper="3" effort="3" velocity="6"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000145" ixy="0" ixz="0" iyy="0.000140313" iyz="0" izz="3.53125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.035 0.04 0.1"/></geometry>
      <material name="body_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.018" length="0.045"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.035 0.04 0.1"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_lower_arm"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0" effort="3" velocity="6"/>
  </joint>
  <link name="r_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.00011225" ixy="0" ixz="0" iyy="0.000109" iyz="0" izz="2.125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.035 0.1"/></geometry>
      <material name="body_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.016" length="0.045"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="body_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.035 0.1"/></geometry>
    </collision>
  </link>
  <joint name="r_hand_joint" type="fixed">
    <parent link="r_lower_arm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <!-- r_hand: centre of the fist, 0.2 m below the shoulder at q = 0 -->
  <link name="r_hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- left leg: yaw, roll, pitch at the hip; knee; pitch, roll at the ankle -->
  <joint name="l_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="l_hip"/>
    <origin xyz="0 0.05 -0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="6" velocity="6"/>
  </joint>
  <link name="l_hip">
    <inertial>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.125e-06" ixy="0" ixz="0" iyy="9.125e-06" iyz="0" izz="1.2e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.025"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.025"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip"/>
    <child link="l_hip2"/>
    <origin xyz="0 0 -0.035" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="1.5" effort="6" velocity="6"/>
  </joint>
  <link name="l_hip2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="6.04167e-05" ixy="0" ixz="0" iyy="6.83333e-05" iyz="0" izz="7.54167e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.045 0.04"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.018" length="0.06"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.045 0.04"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip2"/>
    <child link="l_upper_leg"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="6" velocity="6"/>
  </joint>
  <link name="l_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000492917" ixy="0" ixz="0" iyy="0.000479062" iyz="0" izz="0.000131979"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
      <material name="body_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.022" length="0.056"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
    </collision>
  </link>
  <joint name="l_knee" type="revolute">
    <parent link="l_upper_leg"/>
    <child link="l_lower_leg"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="6" velocity="6"/>
  </joint>
  <link name="l_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004225" ixy="0" ixz="0" iyy="0.000410625" iyz="0" izz="0.000113125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
      <material name="body_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.022" length="0.056"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_lower_leg"/>
    <child link="l_ankle"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="6" velocity="6"/>
  </joint>
  <link name="l_ankle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="5.41667e-05" ixy="0" ixz="0" iyy="5.41667e-05" iyz="0" izz="6.75e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.045 0.035"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.018" length="0.056"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.045 0.035"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="6" velocity="6"/>
  </joint>
  <link name="l_foot">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.00010625" ixy="0" ixz="0" iyy="0.000325" iyz="0" izz="0.00042125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.09 0.02"/></geometry>
      <material name="foot_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.016" length="0.06"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.09 0.02"/></geometry>
    </collision>
  </link>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
  </joint>
  <!-- l_sole: centre of the foot's bottom face, under the ankle; x forward, z up -->
  <link name="l_sole">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

  <!-- right leg: yaw, roll, pitch at the hip; knee; pitch, roll at the ankle -->
  <joint name="r_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="r_hip"/>
    <origin xyz="0 -0.05 -0.01" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.5" upper="1.5" effort="6" velocity="6"/>
  </joint>
  <link name="r_hip">
    <inertial>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.125e-06" ixy="0" ixz="0" iyy="9.125e-06" iyz="0" izz="1.2e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.025"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.025"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip"/>
    <child link="r_hip2"/>
    <origin xyz="0 0 -0.035" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.6" upper="1.5" effort="6" velocity="6"/>
  </joint>
  <link name="r_hip2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="6.04167e-05" ixy="0" ixz="0" iyy="6.83333e-05" iyz="0" izz="7.54167e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.045 0.04"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.018" length="0.06"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.045 0.04"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip2"/>
    <child link="r_upper_leg"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="6" velocity="6"/>
  </joint>
  <link name="r_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000492917" ixy="0" ixz="0" iyy="0.000479062" iyz="0" izz="0.000131979"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
      <material name="body_white"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.022" length="0.056"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
    </collision>
  </link>
  <joint name="r_knee" type="revolute">
    <parent link="r_upper_leg"/>
    <child link="r_lower_leg"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="6" velocity="6"/>
  </joint>
  <link name="r_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004225" ixy="0" ixz="0" iyy="0.000410625" iyz="0" izz="0.000113125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
      <material name="body_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.022" length="0.056"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.045 0.05 0.12"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_lower_leg"/>
    <child link="r_ankle"/>
    <origin xyz="0 0 -0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="6" velocity="6"/>
  </joint>
  <link name="r_ankle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="5.41667e-05" ixy="0" ixz="0" iyy="5.41667e-05" iyz="0" izz="6.75e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.045 0.035"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.018" length="0.056"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.045 0.035"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="6" velocity="6"/>
  </joint>
  <link name="r_foot">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.00010625" ixy="0" ixz="0" iyy="0.000325" iyz="0" izz="0.00042125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.09 0.02"/></geometry>
      <material name="foot_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.016" length="0.06"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.16 0.09 0.02"/></geometry>
    </collision>
  </link>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
  </joint>
  <!-- r_sole: centre of the foot's bottom face, under the ankle; x forward, z up -->
  <link name="r_sole">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>

</robot>
