# Any robot kept from itself: panda's posture task asks for a folded posture in which its
# forearm would go into its base; the collision damper (its URDF's collision geometry, the SRDF's
# pairs) stops each pair of links at d_security, the posture met as well as it can be.
name: panda_self_collision
description: >
  Self-collision avoidance on any robot: a posture task folds panda's arm until its forearm
  would go into its base; the collision damper, hard rows of the hierarchy on every pair of
  links within d_influence, stops the wrist and forearm 3 cm from the base while the posture
  gets as near as it allows.

robot:
  type: urdf
  example_robot_data: panda
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}   # m

initial:
  posture: default                 # the SRDF's

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  tasks:
    - type: posture
      target: default
      joints: {panda_joint2: 1.2, panda_joint4: -2.9, panda_joint6: 3.6}   # rad: folded
      gain: 1.0                    # 1/s
  constraints:
    - {type: velocity_bounds}      # the URDF's
    - {type: joint_limits, gain: 10.0}   # 1/s
    - {type: collision_damper, d_influence: 0.10, d_security: 0.03, xi: 0.2, obstacles: false}   # m, m, m/s

simulation: {dt: 0.01, duration: 6.0}
