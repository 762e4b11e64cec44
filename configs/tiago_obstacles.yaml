# Any robot amidst obstacles: TIAGo (example-robot-data) on its differential-drive base, a 2-D
# laser on the base (a frame added here: the package's URDF has none), a strict hierarchy with
# the laser's velocity damper as a hard constraint, its head camera servoing beyond three obstacles.
name: tiago_obstacles
description: >
  The hqp strategy on a robot no one tailored servoqp to: TIAGo drives its unicycle base (its
  wheels turning with it) between three obstacles that its laser measures, never closer than
  d_security to any of them (the damper, a hard row per obstacle in range), while its head
  camera brings four points 4.5 m ahead to their desired image (level 0), never losing them
  (the field of view, hard rows: 20 px from the image's edges), and a posture task keeps the
  torso and the arm where they start (level 1).

robot:
  type: urdf
  example_robot_data: tiago_no_hand
  base: unicycle                   # inputs [v, omega, torso, arm x 7, head x 2]
  wheels: {left: wheel_left_joint, right: wheel_right_joint, radius: 0.0985, track: 0.4044}   # m
  frames:
    - {name: base_laser, parent: base_footprint, position: [0.2, 0.0, 0.1]}   # m, level

initial:
  x: 0.0                           # m
  y: 0.0                           # m
  theta_deg: 0.0                   # deg
  joints: {torso_lift_joint: 0.15, arm_1_joint: 0.2, arm_2_joint: -1.0, arm_4_joint: 1.5}   # m, rad

scene:
  obstacles:                       # vertical cylinders on the way, m
    - {type: circle, center: [1.3, 0.78], radius: 0.25}   # 0.53 m from the straight path
    - {type: circle, center: [2.1, -0.76], radius: 0.25}
    - {type: circle, center: [2.9, 0.72], radius: 0.2}

sensors:
  camera:
    frame: xtion_rgb_optical_frame
    axes: opencv                   # x right, y down, z forward
    intrinsics: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}   # px
  laser:
    frame: base_laser
    fov_deg: 360.0                 # a full turn: no obstacle beside the base unseen
    max_range: 5.0                 # m
    reference_point: [-0.2, 0.0]   # m, in the laser frame: the base's centre

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  tasks:
    - type: camera_points
      frame: xtion_rgb_optical_frame
      points:                      # m, a vertical square facing -x
        - [4.5, 0.15, 1.35]
        - [4.5, -0.15, 1.35]
        - [4.5, -0.15, 1.05]
        - [4.5, 0.15, 1.05]
      desired_pose: {position: [3.3, 0.0, 1.2], rpy_deg: [-90.0, 0.0, -90.0]}   # looking along +x
      interaction: mean
      gain: 0.3                    # 1/s
      priority: 0
    - {type: posture, gain: 1.0, priority: 1}
  constraints:
    - {type: velocity_bounds, limits: [0.5, 1.0, 0.07, 2.7, 3.66, 4.58, 4.58, 1.95, 1.76, 1.76, 3.0, 3.0]}
    - {type: joint_limits, gain: 5.0}   # 1/s
    - {type: obstacle_damper, d_influence: 0.8, d_security: 0.45, xi: 0.2}   # m, m, m/s: the base's radius is 0.27 m
    - type: field_of_view          # the four points 20 px inside the image, hard rows
      margin_px: 20.0
      points: [[4.5, 0.15, 1.35], [4.5, -0.15, 1.35], [4.5, -0.15, 1.05], [4.5, 0.15, 1.05]]

simulation: {dt: 0.01, duration: 30.0}
