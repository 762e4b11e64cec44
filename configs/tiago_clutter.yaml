# The detour through clutter on a robot no one tailored servoqp to: TIAGo (example-robot-data)
# on its differential-drive base, its head camera on the target, a laser on its base, before
# the wall of configs/clutter.yaml. The damper alone stops the base on the wall; the detour level
# goes round on one side, kept, while the head's pan keeps the target centred. The envelopes
# are the clutter controller's (configs/clutter.yaml), from a point P 0.2 m ahead of the wheels.
name: tiago_clutter
description: >
  Three low cylinders in a wall across TIAGo's straight path (their security circles
  overlap), a fourth beyond it, the target 10 m ahead: a detour level above the pan-centring
  and visual tasks drives the base along the wall's envelope to its end, the head's pan keeping
  the target centred, then the visual task brings the camera to its desired pose; the laser's
  velocity damper keeps the base beyond d_security of every obstacle (hard rows).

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

initial: {x: 0.7, y: 7.0, theta_deg: 0.0, joints_deg: {head_1_joint: 0.0}}

scene:
  target:                          # at the camera's height, facing the robot
    center: [11.0, 7.04]           # m
    facing_deg: 180.0
    side: 0.5                      # m
    desired_distance: 1.0          # m, Z*
  obstacles:                       # configs/clutter.yaml's wall and the one behind it, m
    - {type: circle, center: [4.5, 6.45], radius: 0.25, height: 0.4}
    - {type: circle, center: [4.5, 7.05], radius: 0.25, height: 0.4}    # squarely in the path
    - {type: circle, center: [4.5, 7.65], radius: 0.25, height: 0.4}
    - {type: circle, center: [7.0, 7.6], radius: 0.3, height: 0.4}

sensors:
  camera:
    frame: xtion_rgb_optical_frame
    axes: opencv                   # x right, y down, z forward
    intrinsics: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, width: 640, height: 480}   # px
    interaction: current           # L_red(s, Z)
  laser:
    frame: base_laser
    fov_deg: 360.0                 # a full turn: no obstacle beside the base unseen
    resolution_deg: 0.5
    max_range: 10.0                # m
    reference_point: [0.0, 0.0]    # m, in the laser frame: P, 0.2 m ahead of the wheels' axis
                                   # (a point on the axis cannot move sideways: the detour
                                   # steers P, as the paper's O0, Dx ahead of M)

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  damping: 1.0e-3                  # as configs/tiago_pan_camera.yaml: the base's turn and the pan
                                   # nearly cancel in the image
  tasks:
    - type: detour                 # level 0: round the obstacle in the way, one side kept
      d_engage: 0.7                # m from P: an obstacle closer, in the way, starts a detour
      d_follow: 0.65               # m: the distance kept while going round
      speed: 0.3                   # m/s: P's speed along the envelope
      normal_gain: 5.0             # 1/m
      engage_angle_deg: 5.0        # deg: the target this far into the obstacle starts it
      leave_angle_deg: 10.0        # deg: this far clear of every obstacle ends it
      d_release: 1.2               # m: obstacles within this keep a detour going
      priority: 0
    - {type: pan_centring, gain: 1.0, priority: 1}    # e1 of (3): the target centred, 1/s
    - {type: visual_points, gain: 0.2, priority: 2}   # C (s - s*) of (2), 1/s
  constraints:
    - {type: velocity_bounds, limits: [0.5, 1.0, 1.5]}   # m/s, rad/s, rad/s
    - {type: joint_limits, gain: 5.0}                    # 1/s
    - {type: obstacle_damper, d_influence: 0.7, d_security: 0.6, xi: 0.05}   # m, m, m/s: from P, the base's radius 0.27 m about a centre 0.2 m behind it

simulation: {dt: 0.01, duration: 120.0}
