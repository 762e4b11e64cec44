# Any robot, an SRDF that is not XML.
controller:
  constraints:
  - limits:
    - 0.5
    - 1.0
    - 1.5
    type: velocity_bounds
  - gain: 5.0
    type: joint_limits
  - d_influence: 0.7
    d_security: 0.4
    type: obstacle_damper
    xi: 0.1
  - margin_px: 20.0
    points: &id001
    - - 3.2
      - 1.35
      - 0.485
    - - 3.2
      - 1.05
      - 0.485
    - - 3.2
      - 1.05
      - 0.185
    - - 3.2
      - 1.35
      - 0.185
    type: field_of_view
  law: qp
  mode: hierarchy
  solver: daqp
  tasks:
  - desired_pose:
      position:
      - 2.2
      - 1.2
      - 0.335
      rpy_deg:
      - -90.0
      - 0.0
      - -90.0
    frame: camera_optical_frame
    gain: 0.4
    interaction: mean
    points: *id001
    priority: 0
    type: camera_points
  - gain: 0.5
    joint: pan_joint
    priority: 1
    target: 0.0
    type: joint
description: 'The pan-platform idea on a robot no one tailored servoqp to: the camera
  sits on a point ahead of the axle, which (v, omega) move in the plane, and the pan
  joint turns it; so the camera''s planar pose is fully actuated (three inputs for
  x, y and its heading) and four points seen by it are brought to their desired image,
  exponentially (level 0; the pan head''s return to the front, level 1, gets what
  little that leaves), round an obstacle the laser measures (the damper''s hard rows),
  the points kept in view (the field of view''s hard rows).

  '
initial:
  theta_deg: 0.0
  x: 0.0
  y: 0.0
name: pioneer_pan
robot:
  base: unicycle
  type: urdf
  urdf: ../../robot_description/pioneer_pan.urdf
  wheels:
    left: left_wheel_joint
    radius: 0.0975
    right: right_wheel_joint
    track: 0.33
  srdf: garbage.srdf
scene:
  obstacles:
  - center:
    - 1.0
    - 1.05
    radius: 0.2
    type: circle
sensors:
  camera:
    axes: opencv
    frame: camera_optical_frame
  laser:
    frame: laser_frame
    max_range: 5.0
    reference_point:
    - -0.14
    - 0.0
simulation:
  dt: 0.01
  duration: 30.0
