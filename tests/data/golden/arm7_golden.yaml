# trajectory_msgs/msg/JointTrajectory written by Marionette
# clip 'golden' (clip1), 10 Hz, 11 points; rad, rad/s, rad/s^2 (m for prismatic joints)
# urdf sha256 dd56de4137951d9c92681b03416ec15f886b4482a27e3a517d32f085244cbe5d
header:
  stamp:
    sec: 0
    nanosec: 0
  frame_id: ""
joint_names: ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6", "joint7"]
points:
  - positions: [0, 0.3, 0, -2, 0, 0.84, 0]
    velocities: [0, 0, 0, 0, 0, 0, 0]
    accelerations: [0, 0, 0, 0, 0, 0, 0]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 0
  - positions: [0.0416, 0.3208, 0, -1.9584, 0, 0.86704, 0.0312]
    velocities: [0.768, 0.384, 0, 0.768, 0, 0.4992, 0.576]
    accelerations: [5.76, 2.88, 0, 5.76, 0, 3.744, 4.32]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 100000000
  - positions: [0.1408, 0.3704, 0, -1.8592, 0, 0.93152, 0.1056]
    velocities: [1.152, 0.576, 0, 1.152, 0, 0.7488, 0.864]
    accelerations: [1.92, 0.96, 0, 1.92, 0, 1.248, 1.44]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 200000000
  - positions: [0.2592, 0.4296, 0, -1.7408, 0, 1.00848, 0.1944]
    velocities: [1.152, 0.576, 0, 1.152, 0, 0.7488, 0.864]
    accelerations: [-1.92, -0.96, 0, -1.92, 0, -1.248, -1.44]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 300000000
  - positions: [0.3584, 0.4792, 0, -1.6416, 0, 1.07296, 0.2688]
    velocities: [0.768, 0.384, 0, 0.768, 0, 0.4992, 0.576]
    accelerations: [-5.76, -2.88, 0, -5.76, 0, -3.744, -4.32]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 400000000
  - positions: [0.4, 0.5, 0, -1.6, 0, 1.1, 0.3]
    velocities: [0, 0, 0, 0, 0, 0, 0]
    accelerations: [-9.6, -4.8, 0, -9.6, 0, -6.24, -7.2]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 500000000
  - positions: [0.3584, 0.4792, 0, -1.6416, 0, 1.07296, 0.2688]
    velocities: [-0.768, -0.384, 0, -0.768, 0, -0.4992, -0.576]
    accelerations: [-5.76, -2.88, 0, -5.76, 0, -3.744, -4.32]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 600000000
  - positions: [0.2592, 0.4296, 0, -1.7408, 0, 1.00848, 0.1944]
    velocities: [-1.152, -0.576, 0, -1.152, 0, -0.7488, -0.864]
    accelerations: [-1.92, -0.96, 0, -1.92, 0, -1.248, -1.44]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 700000000
  - positions: [0.1408, 0.3704, 0, -1.8592, 0, 0.93152, 0.1056]
    velocities: [-1.152, -0.576, 0, -1.152, 0, -0.7488, -0.864]
    accelerations: [1.92, 0.96, 0, 1.92, 0, 1.248, 1.44]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 800000000
  - positions: [0.0416, 0.3208, 0, -1.9584, 0, 0.86704, 0.0312]
    velocities: [-0.768, -0.384, 0, -0.768, 0, -0.4992, -0.576]
    accelerations: [5.76, 2.88, 0, 5.76, 0, 3.744, 4.32]
    effort: []
    time_from_start:
      sec: 0
      nanosec: 900000000
  - positions: [0, 0.3, 0, -2, 0, 0.84, 0]
    velocities: [0, 0, 0, 0, 0, 0, 0]
    accelerations: [0, 0, 0, 0, 0, 0, 0]
    effort: []
    time_from_start:
      sec: 1
      nanosec: 0
