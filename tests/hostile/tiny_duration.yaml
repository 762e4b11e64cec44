# A run shorter than a step.
name: paper_method2
description: 'Method 2: the mixed task function e'' = (1 - mu) e_VS + mu e_AV and
  law (15). The base passes an obstacle on its right while the arm compensates, so
  that the camera keeps on performing the positioning task on its "virtual rail" towards
  the target.

  '
scene:
  target:
    center:
    - 9.0
    - 7.04
    facing_deg: 180.0
    side: 0.5
    desired_distance: 1.0
  obstacles:
  - type: circle
    center:
    - 3.5
    - 6.55
    radius: 0.2
    height: 0.4
initial:
  x: 0.7
  y: 7.0
  theta_deg: 0.0
  joints_deg:
    q1: 90.0
    q5: 0.0
controller:
  law: law15
  lambda: 0.1
  q5_star_deg: 0.0
  d0: 0.6
  d_plus: 0.7
bounds:
  v: 0.9
  omega: 1.0
  q1dot: 1.4
  q5dot: 2.0
sensors:
  laser:
    fov_deg: 360.0
    resolution_deg: 0.5
    max_range: 10.0
    noise_std: 0.0
simulation:
  dt: 0.01
  duration: 1.0e-06
