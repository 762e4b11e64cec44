# A polygon obstacle whose corners are not a convex polygon: the message named ConvexPolygon.vertices.
# Values from the paper unless a comment says "choice"; units in each key's name or comment.
name: paper_method2
description: >
  Method 2: the mixed task function e' = (1 - mu) e_VS + mu e_AV and law (15). The base passes an
  obstacle on its right while the arm compensates, so that the camera keeps on performing the
  positioning task on its "virtual rail" towards the target.

scene:
  target:
    # Choice: the paper does not place the target. Straight ahead of the camera at the start
    # (the camera is at x = 1.97 m, y = 7.04 m), 7.03 m away: the camera has 6 m to travel.
    center: [9.0, 7.04]            # m
    facing_deg: 180.0
    side: 0.5                      # m
    desired_distance: 1.0          # m, Z*
  obstacles:
    - {type: polygon, vertices: [[0, 0], [2, 0], [1, 0.2], [2, 2], [0, 2]]}
    # Choice (docs/reproduction.md, ambiguities): a low cylinder 0.25 m from the straight path of O0 (y = 7 m), on its
    # right, where it makes mu rise to 1, the arm compensate, and det(J_T) stay away from 0.
    # Its mirror image is paper_method2_mirror.yaml.
    - type: circle
      center: [3.5, 6.55]
      radius: 0.2
      height: 0.4                  # m, below the arm (drawing only)

initial:                           # "q = [0.7 7 0 90 0]": x, y (m), theta, q1, q5 (deg)
  x: 0.7
  y: 7.0
  theta_deg: 0.0
  joints_deg:
    q1: 90.0
    q5: 0.0

controller:
  law: law15
  lambda: 0.1                      # 1/s
  q5_star_deg: 0.0                 # choice: q5* = q5(0), so that q5dot = 0 while mu = 0
  d0: 0.6                          # m
  d_plus: 0.7                      # m

bounds:                            # "v < 0.9 m/s, omega < 1 rad/s, q1dot < 1.4 rad/s, q5dot < 2 rad/s"
  v: 0.9
  omega: 1.0
  q1dot: 1.4
  q5dot: 2.0

sensors:
  laser:
    fov_deg: 360.0                 # choice: a full turn
    resolution_deg: 0.5
    max_range: 10.0                # m
    noise_std: 0.0

simulation:
  dt: 0.01                         # s
  duration: 120.0                  # s: e' decays as exp(-0.1 t)
