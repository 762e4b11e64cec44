# A deadlock of TIAGo's clutter stack on scene 61 of configs/campaigns/tiago_clutter.yaml:
# past a cluster, a detour takes the laser's point between two obstacles whose envelopes
# overlap (their surfaces 1.27 m apart, passable at d_security, 0.6 m, not at d_follow,
# 0.65 m). There the two obstacles' normals nearly oppose, and so do their tangents on the
# kept side: the envelope followed flipped between them at every step (a third obstacle on
# the edge of d_release decided which one led away), and the command chattered (99 sign
# changes a second) while the damper held the point: stalled at 37.6 s, error 0.5. The detour
# now keeps to the envelope it follows through such a gap, and the run converges. `servoqp run`
# replays it; tests/test_detour.py checks it.
name: tiago_clutter_slot_stall
robot:
  type: urdf
  example_robot_data: tiago_no_hand
  base: unicycle
  wheels:
    left: wheel_left_joint
    right: wheel_right_joint
    radius: 0.0985
    track: 0.4044
  locked_joints:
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
  - name: base_laser
    parent: base_footprint
    position:
    - 0.2
    - 0.0
    - 0.1
initial:
  x: 0.0
  y: 0.0
  theta_deg: -14.497970054
  joints_deg:
    head_1_joint: 14.497970054
scene:
  target:
    center:
    - 7.976243
    - -0.008041
    facing_deg: 180.0
    side: 0.5
    desired_distance: 1.0
  obstacles:
  - type: circle
    center:
    - 1.335465
    - 0.540039
    radius: 0.252437
  - type: circle
    center:
    - 4.092351
    - 0.78692
    radius: 0.344424
  - type: circle
    center:
    - 1.5593
    - -0.643758
    radius: 0.257841
  - type: circle
    center:
    - 3.094095
    - 0.21545
    radius: 0.302028
  - type: circle
    center:
    - 4.969257
    - -0.700303
    radius: 0.117041
sensors:
  camera:
    frame: xtion_rgb_optical_frame
    axes: opencv
    intrinsics:
      fx: 525.0
      fy: 525.0
      cx: 319.5
      cy: 239.5
      width: 640
      height: 480
    interaction: current
  laser:
    frame: base_laser
    fov_deg: 360.0
    resolution_deg: 0.5
    max_range: 10.0
    reference_point:
    - 0.0
    - 0.0
    noise_std: 0.0
simulation:
  dt: 0.01
  duration: 153.18
  image_noise_px: 0.0
  seed: 632999905
description: 'Scene 61 of campaign tiago_clutter (seed 0): the target 7.76 m ahead
  of the camera, the base turned -14.5 deg from it, 5 obstacle(s).'
controller:
  law: qp
  mode: hierarchy
  solver: daqp
  damping: 0.001
  tasks:
  - type: detour
    d_engage: 0.7
    d_follow: 0.65
    speed: 0.3
    normal_gain: 5.0
    engage_angle_deg: 5.0
    leave_angle_deg: 10.0
    d_release: 1.2
    priority: 0
  - type: pan_centring
    gain: 1.0
    priority: 1
  - type: visual_points
    gain: 0.2
    priority: 2
  constraints:
  - type: velocity_bounds
    limits:
    - 0.5
    - 1.0
    - 1.5
  - type: joint_limits
    gain: 5.0
  - type: obstacle_damper
    d_influence: 0.7
    d_security: 0.6
    xi: 0.05
