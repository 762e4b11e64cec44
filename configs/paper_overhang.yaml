# The paper's robot under a shelf: the shelf's board juts over the path at the arm's height,
# and the laser (0.25 m up) sees only its legs. The base passes beneath the board; the
# collision damper keeps the arm from it (the paper robot's URDF collision geometry against the
# scene's solids), the camera on the target as far as the hierarchy allows. Law (15) cannot see
# the board: its d is the base's.
name: paper_overhang
description: >
  Whole-body collision avoidance on the paper's robot: a shelf's board, 0.48-0.53 m up, juts
  over the path from the left; the laser sees only its legs. Under the hierarchy written task
  by task (the visual task, then q5), with the laser's damper on the legs and the collision
  damper on every link against the board and the legs: the base passes beneath the board and
  the arm, which would go through it, swings clear, the target kept in view.

scene:
  target: {center: [9.0, 7.3], facing_deg: 180.0, side: 0.5, desired_distance: 1.0}
  obstacles:
    - {type: box, center: [4.5, 7.45, 0.505], size: [1.2, 0.7, 0.05], yaw_deg: -30.0}   # m, deg: the board, its corner 0.15 m over the path
    - {type: box, center: [5.126, 7.435, 0.24], size: [0.04, 0.04, 0.48], yaw_deg: -30.0}   # its legs, at its far corners
    - {type: box, center: [4.174, 7.985, 0.24], size: [0.04, 0.04, 0.48], yaw_deg: -30.0}

initial: {x: 0.7, y: 7.0, theta_deg: 0.0, joints_deg: {q1: 90.0, q5: 0.0}}

controller:
  law: qp
  mode: hierarchy                  # each priority its own level, 0 the highest
  solver: daqp
  damping: 0.0                     # each level's exact optimum, as hqp
  tasks:
    - {type: visual_points, priority: 0, gain: 0.1}                   # C (s - s*), 1/s
    - {type: joint, joint: q5, target_deg: 0.0, priority: 1, gain: 0.5}
  constraints:
    - {type: velocity_bounds}      # the bounds section below
    - {type: joint_limits, gain: 1.0}                                 # 1/s
    - {type: obstacle_damper, d_influence: 0.7, d_security: 0.6, xi: 0.05}   # m, m, m/s: the base, by its laser
    - {type: collision_damper, d_influence: 0.10, d_security: 0.03, xi: 0.05}   # every link

bounds: {v: 0.9, omega: 1.0, q1dot: 1.4, q5dot: 2.0}   # m/s, rad/s, rad/s, rad/s

simulation: {dt: 0.01, duration: 120.0}
