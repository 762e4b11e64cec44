# Your own controller from the registry's tasks and constraints: the hqp mode of
# hqp_three_obstacles.yaml (without its field of view), written out as a task stack. A test runs
# both and finds the same commands.
name: qp_task_stack
description: >
  The three-obstacle slalom under a strict hierarchy written task by task: the visual task at
  priority 0, q5 -> q5* at priority 1; the velocity bounds, the URDF joint limits and the
  obstacle damper on every obstacle the laser sees, hard.

scene:
  target: {center: [9.0, 7.04], facing_deg: 180.0, side: 0.5, desired_distance: 1.0}
  obstacles:
    - {type: circle, center: [3.0, 6.5], radius: 0.2, height: 0.4}
    - {type: circle, center: [4.2, 7.65], radius: 0.2, height: 0.4}
    - {type: circle, center: [5.4, 6.45], radius: 0.2, height: 0.4}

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
    - {type: obstacle_damper, d_influence: 0.7, d_security: 0.6, xi: 0.05}   # m, m, m/s

bounds: {v: 0.9, omega: 1.0, q1dot: 1.4, q5dot: 2.0}   # m/s, rad/s, rad/s, rad/s

simulation: {dt: 0.01, duration: 120.0}
