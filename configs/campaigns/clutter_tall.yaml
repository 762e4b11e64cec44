# The clutter campaign in three dimensions: obstacles up to 1.5 m tall, and shelves whose board
# juts over the path at the arm's height (the laser, 0.25 m up, sees only their legs). Every
# link of the robot is checked against every obstacle at each step (docs/campaigns.md, "Tall
# obstacles and overhangs").
name: clutter_tall
description: >
  One to five circular obstacles (radius 0.1-0.4 m, 0.3-1.5 m tall) about the straight line
  from the base to a target 6-14 m ahead of the camera, and up to two shelves whose board
  (0.45-0.6 m up) reaches from 0.3 m beside the line to 0.2 m over it, on two legs; the base
  turned up to 45 deg from its line of sight; the paper's gains and bounds; the laser sees what
  lies 0.35-0.65 m up, where the arm is and the collision damper's reach above it.
base: ../paper_method2.yaml        # robot, sensors, bounds, dt; the scene and controller are drawn
seed: 2
scenes: 1000
distribution:
  target_distance: [6.0, 14.0]     # m, from the camera
  heading_deg: [-45.0, 45.0]       # the base's heading from the line of sight
  obstacles:
    count: [1, 5]
    radius: [0.1, 0.4]             # m
    height: [0.3, 1.5]             # m: under the arm (0.41 m) to well above it
    along: [0.15, 0.8]             # of the way from the base to the target
    lateral: [-0.8, 0.8]           # m from the line
    passage: 0.6                   # m: O0 must have a way keeping d_security; else dropped
  overhangs:
    count: [0, 2]
    along: [0.2, 0.8]
    edge: [-0.2, 0.3]              # m: the board's near edge from the line (negative: over it)
    height: [0.45, 0.6]            # m: its lower face (the base's top is 0.35 m up)
    length: [0.6, 1.2]             # m, along the line
    depth: [0.4, 0.8]              # m, across it
success:
  feature_error: 0.05              # ||s - s*||
  budget_s: 60.0                   # s, plus budget_per_m_s per metre of target distance
  budget_per_m_s: 12.0
obstacle_free: false
sensors:                           # over the base scenario's: the laser also sees what the arm
  laser: {band_m: [0.35, 0.65]}    # (0.35-0.525 m up) could meet, and what lies within the
                                   # collision damper's d_influence (0.1 m) above it
link_collisions: true              # every link against every obstacle, at each step
controllers:
  clutter_links:                   # the clutter controller, every link kept by the collision damper,
    law: hqp                       # its detour wide enough for the arm (0.9 m ahead of O0) to
    lambda: 0.1                    # clear what it goes round
    d_influence: 0.7
    d_security: 0.6
    xi: 0.05
    detour: {d_engage: 1.3, d_follow: 1.2, speed: 0.3, normal_gain: 5.0, leave_angle_deg: 10.0,
             d_release: 1.8, centring_gain: 1.0}
    collision: {d_influence: 0.10, d_security: 0.03, xi: 0.05, self_collision: false}
  clutter:                         # configs/clutter.yaml: the base only, by its laser
    law: hqp
    lambda: 0.1
    d_influence: 0.7
    d_security: 0.6
    xi: 0.05
    detour: {d_engage: 0.7, d_follow: 0.65, speed: 0.3, normal_gain: 5.0, leave_angle_deg: 10.0,
             d_release: 1.2, centring_gain: 1.0}
