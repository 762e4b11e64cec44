# The whole body amidst obstacles: TIAGo drives between two pillars to a table and servoes its
# wrist camera on a target standing on the table, the arm reaching over the table's top; the
# laser (on the base, 0.1 m up) sees the pillars and the table's legs, not its top: the
# collision damper keeps every link from the top, the legs and the pillars.
name: tiago_table
description: >
  Whole-body collision avoidance on any robot: TIAGo passes between two pillars its laser keeps
  the base from, then reaches over a table with its wrist camera to the desired image of a
  target standing on it. The laser sees only the table's legs; the collision damper (TIAGo's
  collision geometry against the scene's solids) keeps every link at least 3 cm from the top
  and the pillars while the hierarchy servoes the camera as well as that allows.

robot:
  type: urdf
  example_robot_data: tiago_no_hand
  base: unicycle                   # inputs [v, omega, torso, arm x 7]
  wheels: {left: wheel_left_joint, right: wheel_right_joint, radius: 0.0985, track: 0.4044}   # m
  locked_joints: {head_1_joint: 0.0, head_2_joint: 0.0}   # rad
  frames:
    - {name: wrist_camera, parent: arm_tool_link, position: [0.0, 0.0, 0.03], rpy_deg: [0.0, 0.0, -90.0]}   # z forward, x right, y down
    - {name: base_laser, parent: base_footprint, position: [0.2, 0.0, 0.1]}   # m, level

initial:
  x: 0.0                           # m
  y: 0.0                           # m
  theta_deg: 0.0                   # deg
  joints: {torso_lift_joint: 0.15, arm_1_joint: 1.5, arm_4_joint: 1.5}   # m, rad: the camera ahead

scene:
  target:                          # standing on the table, facing the robot
    center: [4.6, 0.0]             # m
    height: 0.85                   # m: its centre, its lower edge 5 mm above the top
    facing_deg: 180.0
    side: 0.15                     # m
    desired_distance: 0.3          # m, Z*: the camera over the table
  obstacles:
    - {type: circle, center: [1.6, 0.75], radius: 0.2, height: 1.8}    # m: the pillars
    - {type: circle, center: [1.6, -0.75], radius: 0.2, height: 1.8}
    - {type: box, center: [4.5, 0.0, 0.75], size: [0.8, 1.0, 0.04]}     # the table's top, its edge at x 4.1
    - {type: box, center: [4.35, 0.45, 0.365], size: [0.05, 0.05, 0.73]}  # its legs, 0.25 m behind the edge
    - {type: box, center: [4.35, -0.45, 0.365], size: [0.05, 0.05, 0.73]}
    - {type: box, center: [4.85, 0.45, 0.365], size: [0.05, 0.05, 0.73]}
    - {type: box, center: [4.85, -0.45, 0.365], size: [0.05, 0.05, 0.73]}

sensors:
  camera:
    frame: wrist_camera
    axes: opencv
    intrinsics: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}   # px
  laser:
    frame: base_laser
    fov_deg: 360.0
    max_range: 5.0                 # m
    reference_point: [-0.2, 0.0]   # m, in the laser frame: the base's centre

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  damping: 1.0e-3                  # each level's regularisation
  tasks:
    - {type: camera_points, frame: wrist_camera, points: target, desired_pose: target, interaction: mean, gain: 0.5, priority: 0}
    - {type: posture, gain: 1.0, priority: 1}
  constraints:
    - {type: velocity_bounds, limits: [0.5, 1.0, 0.07, 2.7, 3.66, 4.58, 4.58, 1.95, 1.76, 1.76]}
    - {type: joint_limits, gain: 5.0}   # 1/s
    - {type: obstacle_damper, d_influence: 0.8, d_security: 0.45, xi: 0.2}   # m, m, m/s: the base by its laser
    - {type: collision_damper, d_influence: 0.10, d_security: 0.03, xi: 0.1, self_collision: false}   # every link

simulation: {dt: 0.01, duration: 40.0}
