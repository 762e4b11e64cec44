# Method 1 (sec. 4, the pan platform) on a robot no one tailored servoqp to: the Pioneer-like
# unicycle of pioneer_pan.yaml, its camera on a pan head 0.103 m ahead of the axle
# (robot_description/pioneer_pan.urdf). Its shape is the paper's without q5 (PaperShape): the
# pan joint is q1, offset by 90 deg (the paper's q1 = 90 deg looks forward, the pan's 0 does).
name: pioneer_method1
description: >
  Method 1 on the Pioneer with a pan head: the camera's lateral image error is servoed by the
  pan joint and the base's turn, v held outside, until the camera is close enough for the final
  positioning task (2); an obstacle on the way is passed by the blend (9) of laws (7) and (8).

robot:
  type: urdf
  urdf: ../robot_description/pioneer_pan.urdf
  base: unicycle                   # inputs [v, omega, pan]
  wheels: {left: left_wheel_joint, right: right_wheel_joint, radius: 0.0975, track: 0.33}   # m

initial:
  x: 0.0                           # m
  y: 0.0                           # m
  theta_deg: 0.0                   # deg; the pan at 0: the camera forward

scene:
  target:
    center: [6.0, 0.3]             # m, at the camera's height
    facing_deg: 180.0
    side: 0.4                      # m
    desired_distance: 1.0          # m, Z*
  obstacles:
    - {type: circle, center: [3.0, 0.55], radius: 0.2}   # m, beside the way

sensors:
  camera: {frame: camera_optical_frame, axes: opencv}    # 600 px focal length, 640 x 480
  laser: {frame: laser_frame, max_range: 5.0}             # d from M (method 1 asks for it)

controller:
  law: method1
  lambda2: 1.0                     # 1/s
  lambda_final: 0.5                # 1/s
  d_plus: 1.2                      # m: the Pioneer's scale (the paper's 5, 3, 2 m for its base)
  d0: 0.8                          # m
  d_minus: 0.5                     # m
  v_max: 0.4                       # m/s
  v_sec: 0.2                       # m/s
  final_switch_error: 0.3          # the final task (2) below this ||e||

bounds: {v: 0.5, omega: 1.0, qdot_pan_joint: 1.5}        # m/s, rad/s, rad/s

simulation: {dt: 0.01, duration: 40.0}
