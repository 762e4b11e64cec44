# Any robot: panda from example-robot-data, a camera on its hand servoing on four points (level
# 0), a posture below it (level 1), within every URDF limit.
name: panda_camera
description: >
  Image-based visual servoing on any robot: the camera on panda's hand (the panda_hand frame,
  z forward) brings four points to their desired image, while a posture task keeps the arm
  near its reference, all within the URDF's position and velocity limits.

robot:
  type: urdf
  example_robot_data: panda
  locked_joints: {panda_finger_joint1: 0.0, panda_finger_joint2: 0.0}   # m

initial:
  posture: default                 # the SRDF's
  joints: {panda_joint1: 0.35, panda_joint4: -2.2, panda_joint6: 1.9}   # rad

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  tasks:
    - type: camera_points
      frame: panda_hand
      points:                      # m, a 10 cm square on the table, 0.45 m below the goal
        - [0.257, -0.05, 0.14]
        - [0.357, -0.05, 0.14]
        - [0.357, 0.05, 0.14]
        - [0.257, 0.05, 0.14]
      desired_pose: {position: [0.307, 0.0, 0.59], rpy_deg: [180.0, 0.0, 0.0]}   # looking down
      interaction: mean
      gain: 1.0                    # 1/s
      priority: 0
    - {type: posture, target: default, gain: 1.0, priority: 1}
  constraints:
    - {type: velocity_bounds}      # the URDF's
    - {type: joint_limits, gain: 5.0}   # 1/s

simulation: {dt: 0.01, duration: 8.0}
