# Random clutter about the path of the Pioneer with a pan head (configs/pioneer_method1.yaml):
# the clutter stack (a detour level above pan-centring and the visual task) and method 1 (sec.
# 4, the pan platform), side by side (docs/campaigns.md).
name: pioneer_clutter
description: >
  One to five circular obstacles (radius 0.1-0.3 m) about the straight line from the Pioneer's
  base to a target 4-10 m ahead of its camera, the base turned up to 45 deg from it (the pan
  points the camera), the Pioneer's bounds.
base: ../pioneer_method1.yaml      # robot, sensors, bounds, dt; the scene and controller are drawn
seed: 0
scenes: 1000
distribution:
  target_distance: [4.0, 10.0]     # m, from the camera
  heading_deg: [-45.0, 45.0]       # the base's heading from the line of sight
  obstacles:
    count: [1, 5]
    radius: [0.1, 0.3]             # m
    along: [0.15, 0.8]             # of the way from the base to the target
    lateral: [-0.6, 0.6]           # m from the line
    passage: 0.45                  # m: the pan axis must have a way keeping d_security
success:
  feature_error: 0.05              # ||s - s*||
  budget_s: 60.0                   # s, plus budget_per_m_s per metre of target distance
  budget_per_m_s: 12.0
obstacle_free: 100                 # the first 100 scenes also run without their obstacles
controllers:
  clutter:                         # d from the laser, 0.14 m ahead of the axle (P)
    law: qp
    mode: hierarchy
    solver: daqp
    damping: 1.0e-3
    tasks:
      - {type: detour, d_engage: 0.55, d_follow: 0.5, speed: 0.25, normal_gain: 5.0,
         engage_angle_deg: 5.0, leave_angle_deg: 10.0, d_release: 1.0,
         priority: 0}
      - {type: pan_centring, gain: 1.0, priority: 1}
      - {type: visual_points, gain: 0.2, priority: 2}
    constraints:
      - {type: velocity_bounds, limits: [0.5, 1.0, 1.5]}   # m/s, rad/s, rad/s
      - {type: joint_limits, gain: 5.0}
      - {type: obstacle_damper, d_influence: 0.55, d_security: 0.45, xi: 0.05}   # m, m, m/s
  method1:                         # configs/pioneer_method1.yaml's
    law: method1
    lambda2: 1.0
    lambda_final: 0.5
    d_plus: 1.2
    d0: 0.8
    d_minus: 0.5
    v_max: 0.4
    v_sec: 0.2
    final_switch_error: 0.3
