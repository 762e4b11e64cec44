# Random clutter about TIAGo's path (configs/tiago_clutter.yaml: its base, its head camera on the
# target, a laser on its base): the clutter stack (a detour level above pan-centring and the
# visual task) and the same stack without the detour, side by side (docs/campaigns.md).
name: tiago_clutter
description: >
  One to five circular obstacles (radius 0.1-0.4 m) about the straight line from TIAGo's base
  to a target 6-14 m ahead of its head camera, the base turned up to 45 deg from it (the head's
  pan points the camera), TIAGo's bounds and the clutter stack's gains.
base: ../tiago_clutter.yaml        # robot, sensors, bounds, dt; the scene and controller are drawn
seed: 0
scenes: 1000
distribution:
  target_distance: [6.0, 14.0]     # m, from the camera
  heading_deg: [-45.0, 45.0]       # the base's heading from the line of sight (head_1 turns 75 deg)
  obstacles:
    count: [1, 5]
    radius: [0.1, 0.4]             # m
    along: [0.15, 0.8]             # of the way from the base to the target
    lateral: [-0.8, 0.8]           # m from the line
    passage: 0.6                   # m: the head's axis (Dx ahead of the wheels) must have a way
                                   # keeping d_security; else dropped
success:
  feature_error: 0.05              # ||s - s*||
  budget_s: 60.0                   # s, plus budget_per_m_s per metre of target distance
  budget_per_m_s: 12.0
obstacle_free: 100                 # the first 100 scenes also run without their obstacles
controllers:
  clutter: &clutter                # configs/tiago_clutter.yaml's stack
    law: qp
    mode: hierarchy
    solver: daqp
    damping: 1.0e-3
    tasks:
      - {type: detour, d_engage: 0.7, d_follow: 0.65, speed: 0.3, normal_gain: 5.0,
         engage_angle_deg: 5.0, leave_angle_deg: 10.0, d_release: 1.2,
         priority: 0}
      - {type: pan_centring, gain: 1.0, priority: 1}
      - {type: visual_points, gain: 0.2, priority: 2}
    constraints:
      - {type: velocity_bounds, limits: [0.5, 1.0, 1.5]}   # m/s, rad/s, rad/s
      - {type: joint_limits, gain: 5.0}
      - {type: obstacle_damper, d_influence: 0.7, d_security: 0.6, xi: 0.05}   # m, m, m/s
  hqp:                             # the same without its detour level
    law: qp
    mode: hierarchy
    solver: daqp
    damping: 1.0e-3
    tasks:
      - {type: pan_centring, gain: 1.0, priority: 0}
      - {type: visual_points, gain: 0.2, priority: 1}
    constraints:
      - {type: velocity_bounds, limits: [0.5, 1.0, 1.5]}
      - {type: joint_limits, gain: 5.0}
      - {type: obstacle_damper, d_influence: 0.7, d_security: 0.6, xi: 0.05}
