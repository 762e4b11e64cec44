# Beyond the paper: three obstacles closer to each other than 2 d+ (the paper assumes more than
# 2 d+ = 1.4 m between obstacles, so that it can consider each one alone), driven by the strict
# hierarchy: the visual task on top, the velocity damper on every obstacle in view as a hard row.
name: hqp_three_obstacles
description: >
  The scene of method 2 with three low cylinders in a slalom along the path, each 1.26-1.30 m
  from the next (surface to surface), run by the hqp mode: the base weaves between them at
  0.6 m from O0 while the camera keeps on its rail towards the target.

scene:
  target:
    center: [9.0, 7.04]            # m, as in paper_method2.yaml
    facing_deg: 180.0
    side: 0.5
    desired_distance: 1.0
  obstacles:
    - {type: circle, center: [3.0, 6.5], radius: 0.2, height: 0.4}    # right of the path
    - {type: circle, center: [4.2, 7.65], radius: 0.2, height: 0.4}   # left, 1.26 m from the first
    - {type: circle, center: [5.4, 6.45], radius: 0.2, height: 0.4}   # right, 1.30 m from the second

initial: {x: 0.7, y: 7.0, theta_deg: 0.0, joints_deg: {q1: 90.0, q5: 0.0}}

controller:
  law: hqp
  lambda: 0.1                      # 1/s, the visual task's gain (as law (15))
  q5_star_deg: 0.0
  q5_gain: 0.5                     # 1/s
  d_influence: 0.7                 # m: the damper acts below this distance from O0 (d+)
  d_security: 0.6                  # m: never closer than this (d0)
  xi: 0.05                         # m/s
  field_of_view_margin_px: 20.0    # px: every target point stays 20 px inside the image (hard)
  solver: daqp

bounds: {v: 0.9, omega: 1.0, q1dot: 1.4, q5dot: 2.0}   # section 6, method 2

sensors:
  laser:
    fov_deg: 360.0
    resolution_deg: 0.5
    max_range: 10.0

simulation:
  dt: 0.01                         # s
  duration: 120.0                  # s
