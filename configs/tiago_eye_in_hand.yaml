# Law (15)'s strategy on a robot no one tailored servoqp to: a camera on TIAGo's wrist (a frame
# added here), the visual task mixed with d - d0 by mu(d) as a task stack, the torso and the
# seven arm joints redundant. tests/test_mounted_laser.py runs hqp on the same scene.
name: tiago_eye_in_hand
description: >
  Eye-in-hand visual servoing with obstacle avoidance, as law (15) mixes it: the task is
  e' = (1 - mu(d)) e_VS + mu(d) e_AV with e_VS = [s - s*; q_arm1 - q_arm1*] and
  e_AV = [s - s*; d - d0], d from a laser on TIAGo's base. Far from the obstacle the arm's
  first joint is held; near it, the distance to the obstacle is regulated to d0 instead, while
  the camera on the wrist keeps on converging to its desired image, the base, the torso and the
  arm sharing the motion (a posture task at the lower level).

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
  target:                          # at the camera's height (0.48 m), facing the robot
    center: [4.0, 0.0]             # m
    facing_deg: 180.0
    side: 0.3                      # m
    desired_distance: 1.0          # m, Z*
  obstacles:
    - {type: circle, center: [1.8, -0.75], radius: 0.2}   # m, on the right of the path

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
    - type: blend                  # e' of (14): J_T of (15) with its J_mu term
      d_start: 0.8                 # m, d+ (mu starts rising)
      d_end: 0.6                   # m, d0 (mu = 1)
      gain: 0.3                    # 1/s, lambda
      priority: 0
      a:                           # e_VS
        type: stack
        tasks:
          - {type: camera_points, frame: wrist_camera, points: target, desired_pose: target, interaction: mean}
          - {type: joint, joint: arm_1_joint, target: 1.5}
      b:                           # e_AV
        type: stack
        tasks:
          - {type: camera_points, frame: wrist_camera, points: target, desired_pose: target, interaction: mean}
          - {type: distance, d0: 0.6}
    - {type: posture, gain: 1.0, priority: 1}
  constraints:
    - {type: velocity_bounds, limits: [0.5, 1.0, 0.07, 2.7, 3.66, 4.58, 4.58, 1.95, 1.76, 1.76]}
    - {type: joint_limits, gain: 5.0}   # 1/s

simulation: {dt: 0.01, duration: 30.0}
