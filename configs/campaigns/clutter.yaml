# Random clutter about the path of the paper's robot: the clutter controller (hqp with a detour
# level), hqp and the paper's laws side by side, each scene drawn from its own seed
# (docs/campaigns.md).
name: clutter
description: >
  One to five circular obstacles (radius 0.1-0.4 m) scattered about the straight line from the
  base to a target 6-14 m ahead of the camera, the base turned up to 45 deg from it, the
  paper's gains and bounds.
base: ../paper_method2.yaml        # robot, sensors, bounds, dt; the scene and controller are drawn
seed: 0
scenes: 1000
distribution:
  target_distance: [6.0, 14.0]     # m, from the camera
  heading_deg: [-45.0, 45.0]       # the base's heading from the line of sight
  obstacles:
    count: [1, 5]
    radius: [0.1, 0.4]             # m
    along: [0.15, 0.8]             # of the way from the base to the target
    lateral: [-0.8, 0.8]           # m from the line
    passage: 0.6                   # m: O0 must have a way keeping d_security; else dropped
success:
  feature_error: 0.05              # ||s - s*||
  budget_s: 60.0                   # s, plus budget_per_m_s per metre of target distance
  budget_per_m_s: 12.0
obstacle_free: 100                 # the first 100 scenes also run without their obstacles
controllers:                       # the paper's values (configs/paper_*.yaml), hqp's bundled ones
  clutter:                         # configs/clutter.yaml: hqp, and a detour level above the visual task
    law: hqp
    lambda: 0.1
    d_influence: 0.7
    d_security: 0.6
    xi: 0.05
    detour: {d_engage: 0.7, d_follow: 0.65, speed: 0.3, normal_gain: 5.0, leave_angle_deg: 10.0,
             d_release: 1.2, centring_gain: 1.0}
  hqp: {law: hqp, lambda: 0.1, d_influence: 0.7, d_security: 0.6, xi: 0.05}
  law15: {law: law15, lambda: 0.1, d0: 0.6, d_plus: 0.7}
  law16: {law: law16, lambda_vs: 0.1, lambda_av: 1.0, d0: 0.6, d_minus: 0.5}
  method1: {law: method1, d_plus: 5.0, d0: 3.0, d_minus: 2.0, v_max: 0.9, v_sec: 0.5}
