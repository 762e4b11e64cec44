# Any robot on a unicycle base: TIAGo (example-robot-data) drives its differential-drive base
# and turns its head so that its head camera sees four points as desired.
name: tiago_camera
description: >
  Image-based visual servoing with a wheeled robot no one tailored servoqp to: TIAGo's base is
  a unicycle (inputs v and omega; its two wheels turn with it, rolling without slipping), its
  head camera (xtion_rgb_optical_frame, z forward) servoes on a 30 cm square 2.5 m ahead and
  1 m to the left, while a posture task keeps the torso and the arm near their start, within
  the URDF's limits and bounds on the base's speed.

robot:
  type: urdf
  example_robot_data: tiago_no_hand
  base: unicycle                   # inputs [v, omega, torso, arm x 7, head x 2]
  wheels: {left: wheel_left_joint, right: wheel_right_joint, radius: 0.0985, track: 0.4044}   # m

initial:
  x: 0.0                           # m
  y: 0.0                           # m
  theta_deg: 0.0                   # deg
  joints: {torso_lift_joint: 0.15, arm_1_joint: 0.2, arm_2_joint: -1.0, arm_4_joint: 1.5}   # m, rad: arm tucked

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  tasks:
    - type: camera_points
      frame: xtion_rgb_optical_frame
      points:                      # m, a vertical square facing -x
        - [2.5, 1.15, 1.35]
        - [2.5, 0.85, 1.35]
        - [2.5, 0.85, 1.05]
        - [2.5, 1.15, 1.05]
      desired_pose: {position: [1.3, 1.0, 1.2], rpy_deg: [-90.0, 0.0, -90.0]}   # looking along +x
      interaction: mean
      gain: 0.5                    # 1/s
      priority: 0
    - {type: posture, gain: 1.0, priority: 1}   # the initial state's torso, arm and head
  constraints:
    - {type: velocity_bounds, limits: [0.5, 1.0, 0.07, 2.7, 3.66, 4.58, 4.58, 1.95, 1.76, 1.76, 3.0, 3.0]}
    - {type: joint_limits, gain: 5.0}   # 1/s

simulation: {dt: 0.01, duration: 15.0}
