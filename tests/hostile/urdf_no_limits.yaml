# Any robot, its URDF with a revolute joint without <limit>: urdfdom printed two C++ lines first.
name: pioneer_pan
description: >
  The pan-platform idea on a robot no one tailored servoqp to: the camera sits on a point
  ahead of the axle, which (v, omega) move in the plane, and the pan joint turns it; so the
  camera's planar pose is fully actuated (three inputs for x, y and its heading) and four
  points seen by it are brought to their desired image, exponentially (level 0; the pan head's
  return to the front, level 1, gets what little that leaves), round an obstacle the laser
  measures (the damper's hard rows), the points kept in view (the field of view's hard rows).

robot:
  type: urdf
  urdf: no_limits.urdf
  base: unicycle                   # inputs [v, omega, pan]
  wheels: {left: left_wheel_joint, right: right_wheel_joint, radius: 0.0975, track: 0.33}   # m

initial:
  x: 0.0                           # m
  y: 0.0                           # m
  theta_deg: 0.0                   # deg

scene:
  obstacles:
    - {type: circle, center: [1.0, 1.05], radius: 0.2}   # m, beside the way

sensors:
  camera: {frame: camera_optical_frame, axes: opencv}    # 600 px focal length, 640 x 480
  laser: {frame: laser_frame, max_range: 5.0, reference_point: [-0.14, 0.0]}   # d from the axle's middle

controller:
  law: qp
  mode: hierarchy
  solver: daqp
  tasks:
    - type: camera_points
      frame: camera_optical_frame
      points: &points              # m, a vertical square facing -x, at the camera's height
        - [3.2, 1.35, 0.485]
        - [3.2, 1.05, 0.485]
        - [3.2, 1.05, 0.185]
        - [3.2, 1.35, 0.185]
      desired_pose: {position: [2.2, 1.2, 0.335], rpy_deg: [-90.0, 0.0, -90.0]}   # looking along +x
      interaction: mean
      gain: 0.4                    # 1/s
      priority: 0
    - {type: joint, joint: pan_joint, target: 0.0, gain: 0.5, priority: 1}   # rad
  constraints:
    - {type: velocity_bounds, limits: [0.5, 1.0, 1.5]}   # m/s, rad/s, rad/s
    - {type: joint_limits, gain: 5.0}
    - {type: obstacle_damper, d_influence: 0.7, d_security: 0.4, xi: 0.1}   # m, m, m/s
    - {type: field_of_view, margin_px: 20.0, points: *points}

simulation: {dt: 0.01, duration: 30.0}
