# The clutter campaign made hard, where the detour's two failures were found (tests/cases/): a
# narrow pair across the path, an obstacle by the goal, the base turned far from its target
# (docs/campaigns.md, "The hard clutter campaign").
name: clutter_hard
description: >
  One to six circular obstacles (radius 0.1-0.4 m) about the straight line from the base to a
  target 6-14 m ahead of the camera, down to 0.1 m apart and 0.5 m from the target, the base
  turned up to 85 deg from its line of sight; the paper's gains and bounds.
base: ../paper_method2.yaml        # robot, sensors, bounds, dt; the scene and controller are drawn
seed: 1
scenes: 1000
distribution:
  target_distance: [6.0, 14.0]     # m, from the camera
  heading_deg: [-85.0, 85.0]       # the base's heading from the line of sight
  obstacles:
    count: [1, 6]
    radius: [0.1, 0.4]             # m
    along: [0.15, 0.97]            # of the way from the base to the target
    lateral: [-0.8, 0.8]           # m from the line
    gap: 0.1                       # m: two obstacles as close as this (a narrow pair)
    target_clearance: 0.5          # m: an obstacle's surface as near the target as this
    passage: 0.6                   # m: O0 must have a way keeping d_security; else dropped
success:
  feature_error: 0.05              # ||s - s*||
  budget_s: 60.0                   # s, plus budget_per_m_s per metre of target distance
  budget_per_m_s: 12.0
obstacle_free: 100                 # the first 100 scenes also run without their obstacles
controllers:
  clutter:                         # configs/clutter.yaml: hqp, and a detour level above the visual task
    law: hqp
    lambda: 0.1
    d_influence: 0.7
    d_security: 0.6
    xi: 0.05
    detour: {d_engage: 0.7, d_follow: 0.65, speed: 0.3, normal_gain: 5.0, leave_angle_deg: 10.0,
             d_release: 1.2, centring_gain: 1.0}
  hqp: {law: hqp, lambda: 0.1, d_influence: 0.7, d_security: 0.6, xi: 0.05}
