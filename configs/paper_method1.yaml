# Section 6, first simulation: method 1 (sec. 4), the pan platform.
# Values from the paper unless a comment says "choice"; units in each key's name or comment.
name: paper_method1
description: >
  Method 1: the camera on a pan platform keeps the target centred while the base drives towards
  it; near the obstacle the base follows the envelope xi_- (laws (7), (8) combined by (9)).

scene:
  target:
    # Choice: the paper does not place the target. 15 m beyond the obstacle, so that the
    # straight line from the start to the target crosses the obstacle (docs/reproduction.md, ambiguities).
    center: [15.0, 0.0]            # m
    facing_deg: 180.0              # the target faces the robot (its normal points to -x)
    side: 0.5                      # m, choice: a 0.5 m square
    desired_distance: 1.0          # m, Z*: choice
  obstacles:
    - type: circle                 # "a vertical cylinder of radius 1 m centered at the origin"
      center: [0.0, 0.0]
      radius: 1.0
      height: 0.4                  # m, below the arm (drawing only)

initial:                           # "[-15 0 pi/4]"
  x: -15.0
  y: 0.0
  theta_deg: 45.0
  joints_deg:
    q1: 45.0                       # choice: the camera looks at the target (theta + q1 - 90 = 0)
    q5: 0.0                        # locked at 0 in method 1

controller:
  law: method1
  d_plus: 5.0                      # m
  d0: 3.0                          # m
  d_minus: 2.0                     # m
  v_max: 0.9                       # m/s
  v_sec: 0.5                       # m/s
  lambda2: 1.0                     # 1/s, choice: not given
  lambda_final: 0.5                # 1/s, choice: not given
  acceleration_time: 1.0           # s, choice: v = v_max (1 - exp(-t / 1 s))
  phi_bar: bisector                # docs/reproduction.md, ambiguities: the text's "bisector" reading, (1 - exp(-t)/2) phi
  alpha_bar: bisector              # as printed for alpha_bar: alpha (1 - exp(-(t - t0))/2)
  phi_end_deg: 3.0                 # choice: the arm must have turned 3 deg before q1 = 90 deg ends it
  final_switch_error: 0.67         # choice (docs/reproduction.md, ambiguities): ||C (s - s*)|| < 0.67, ~2 m from the goal

bounds:                            # "v_max = 0.9 m/s, omega_max = 1 rad/s, q1dot_max = 2 rad/s"
  v: 0.9
  omega: 1.0
  q1dot: 2.0

sensors:
  laser:
    fov_deg: 360.0                 # choice: a full turn, so the obstacle stays seen beside the base
    resolution_deg: 0.5
    max_range: 10.0                # m, beyond d_plus
    noise_std: 0.0

simulation:
  dt: 0.01                         # s
  duration: 70.0                   # s
