# tiago_pan_camera.yaml on detections: the target's marker rendered in TIAGo's head camera (its
# own frame, pose and intrinsics, the obstacles in front drawn over it) at 30 Hz, blurred and
# noisy, and detected; the task stack servoes on the detected corners instead of the exact
# projection (docs/sensors.md, "From pixels").
name: tiago_pan_camera_detection
description: >
  TIAGo drives its unicycle base (its wheels turning with it) towards a four-point target 6 m
  ahead while its head's pan joint keeps the target centred in the head camera's image (method
  1's pan-centring task e1, level 0) and the paper's visual task C (s - s*) brings the camera
  to its desired pose (level 1). The torso, the arm and the head's tilt are locked: the inputs
  are v, omega and the pan, the paper's pan platform. The laser's velocity damper keeps the
  base beyond d_security of three obstacles (hard rows), the field of view keeps the target
  20 px inside the image (hard rows).

robot:
  type: urdf
  example_robot_data: tiago_no_hand
  base: unicycle                   # inputs [v, omega, head pan]
  wheels: {left: wheel_left_joint, right: wheel_right_joint, radius: 0.0985, track: 0.4044}   # m
  locked_joints:                   # m, rad: the torso up, the arm tucked, the head level
    torso_lift_joint: 0.15
    arm_1_joint: 0.2
    arm_2_joint: -1.0
    arm_3_joint: 0.0
    arm_4_joint: 1.5
    arm_5_joint: 0.0
    arm_6_joint: 0.0
    arm_7_joint: 0.0
    head_2_joint: 0.0
  frames:
    - {name: base_laser, parent: base_footprint, position: [0.2, 0.0, 0.1]}   # m, level

initial:
  x: 0.0                           # m
  y: 0.0                           # m
  theta_deg: 0.0                   # deg
  joints_deg: {head_1_joint: 0.0}  # the pan: the camera looks ahead

scene:
  target:                          # at the camera's height (1.22 m), facing the robot
    center: [6.0, 0.0]             # m
    facing_deg: 180.0
    side: 0.3                      # m
    desired_distance: 1.0          # m, Z*
  obstacles:                       # vertical cylinders by the way, m: 0.52-0.55 m from the straight path
    - {type: circle, center: [1.6, 0.75], radius: 0.2}
    - {type: circle, center: [2.9, -0.8], radius: 0.25}
    - {type: circle, center: [4.1, 0.72], radius: 0.2}

sensors:
  camera:
    frame: xtion_rgb_optical_frame
    axes: opencv                   # x right, y down, z forward
    intrinsics: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}   # px
    interaction: current           # L_red(s, Z): e decays at the gain, also far from the target
    features: detection            # the marker rendered in the head camera's image and detected
    marker: {dictionary: DICT_4X4_50, id: 0, border: 0.25}  # the white sheet round it: of its side
    frame_rate_hz: 30.0            # Hz: a frame every third 100 Hz step
    image_blur_px: 0.7             # px, Gaussian blur of each frame
    image_grey_noise: 3.0          # grey levels (0-255), Gaussian noise of each frame
    max_jump_px: 20.0              # px: a detection whose corners jump farther is rejected
  laser:
    frame: base_laser
    fov_deg: 360.0                 # a full turn: no obstacle beside the base unseen
    max_range: 5.0                 # m
    reference_point: [-0.2, 0.0]   # m, in the laser frame: the base's centre

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  damping: 1.0e-3                  # each level's regularisation: the base's turn and the pan
                                   # nearly cancel in the image, a direction the levels leave
                                   # ill-conditioned (undamped, omega chatters at its bound)
  tasks:
    - {type: pan_centring, gain: 1.0, priority: 0}    # e1 of (3): the target centred, 1/s
    - {type: visual_points, gain: 0.2, priority: 1}   # C (s - s*) of (2), 1/s
  constraints:
    - {type: velocity_bounds, limits: [0.5, 1.0, 1.5]}   # m/s, rad/s, rad/s
    - {type: joint_limits, gain: 5.0}                    # 1/s
    - {type: obstacle_damper, d_influence: 0.8, d_security: 0.45, xi: 0.2}   # m, m, m/s: the base's radius is 0.27 m
    - {type: field_of_view, margin_px: 20.0}             # the target's points, hard rows

simulation: {dt: 0.01, duration: 40.0}
