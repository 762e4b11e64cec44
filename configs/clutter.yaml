# Beyond the paper: a wall of obstacles squarely across the path, and one more behind it. The
# velocity damper alone stops the base on the wall (hqp ends "stalled"); the clutter controller
# is hqp with a detour level above the visual task, the one the campaign of
# configs/campaigns/clutter.yaml measured (docs/campaigns.md): it goes round on one side, kept,
# while the arm keeps the camera on the target.
name: clutter
description: >
  Three low cylinders in a wall across the straight path (their 0.6 m security circles
  overlap), a fourth beyond it, the target 9 m ahead: the base follows the wall's envelope to
  its end, passes the fourth obstacle, and the camera reaches its desired image.

scene:
  target:
    center: [11.0, 7.04]           # m: 9 m ahead of the camera (x = 1.97 m at the start)
    facing_deg: 180.0
    side: 0.5
    desired_distance: 1.0
  obstacles:
    - {type: circle, center: [4.5, 6.45], radius: 0.25, height: 0.4}
    - {type: circle, center: [4.5, 7.05], radius: 0.25, height: 0.4}    # squarely in the path
    - {type: circle, center: [4.5, 7.65], radius: 0.25, height: 0.4}
    - {type: circle, center: [7.0, 7.6], radius: 0.3, height: 0.4}

initial: {x: 0.7, y: 7.0, theta_deg: 0.0, joints_deg: {q1: 90.0, q5: 0.0}}

controller:                        # configs/campaigns/clutter.yaml's "clutter"
  law: hqp
  lambda: 0.1                      # 1/s, the visual task's gain (as law (15))
  d_influence: 0.7                 # m: the damper acts below this distance from O0 (d+)
  d_security: 0.6                  # m: never closer than this (d0)
  xi: 0.05                         # m/s
  detour:
    d_engage: 0.7                  # m: an obstacle closer than this, in the way, starts a detour
    d_follow: 0.65                 # m: the distance kept while going round
    speed: 0.3                     # m/s: O0's speed along the envelope
    normal_gain: 5.0               # 1/m: the pull back onto d_follow
    engage_angle_deg: 5.0          # deg: ... and the target this far into it (not grazing it)
    leave_angle_deg: 10.0          # deg: the target this far clear of every obstacle ends it
    d_release: 1.2                 # m: obstacles within this keep a detour going
    centring_gain: 1.0             # 1/s: the arm keeps the target centred meanwhile

bounds: {v: 0.9, omega: 1.0, q1dot: 1.4, q5dot: 2.0}   # section 6, method 2

sensors:
  laser:
    fov_deg: 360.0
    resolution_deg: 0.5
    max_range: 10.0

simulation:
  dt: 0.01                         # s
  duration: 170.0                  # s: 60 s + 12 s per metre of target distance (the campaign's budget)
