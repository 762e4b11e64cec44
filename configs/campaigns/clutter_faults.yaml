# The clutter controller of configs/campaigns/clutter.yaml on its first 10 scenes, under sensor
# faults and noise (docs/campaigns.md, "Faults"; docs/sensors.md): each scene once per level.
name: clutter_faults
description: >
  The scenes of the clutter campaign (the same seed: the same first scenes), the clutter
  controller under lost camera frames, lost and spurious laser echoes, range and pixel noise
  (with the features as measured, and low-passed at 1 Hz), a latency of 3 steps, actuator rate
  limits, and the camera from pixels (a printed marker detected at 30 Hz) beside the exact
  projection.
base: ../paper_method2.yaml
seed: 0
scenes: 10
distribution:
  target_distance: [6.0, 14.0]
  heading_deg: [-45.0, 45.0]
  obstacles:
    count: [1, 5]
    radius: [0.1, 0.4]
    along: [0.15, 0.8]
    lateral: [-0.8, 0.8]
    passage: 0.6
success:
  feature_error: 0.05
  budget_s: 60.0
  budget_per_m_s: 12.0
obstacle_free: false
controllers:
  clutter:
    law: hqp
    lambda: 0.1
    d_influence: 0.7
    d_security: 0.6
    xi: 0.05
    detour: {d_engage: 0.7, d_follow: 0.65, speed: 0.3, normal_gain: 5.0, leave_angle_deg: 10.0,
             d_release: 1.2, centring_gain: 1.0}
fault_levels:
  none: {}
  frames_20: {sensors: {camera: {dropout: 0.2}}}                     # 20 % of the frames lost
  laser_10: {sensors: {laser: {dropout: 0.1, spurious: 0.001}}}      # beams lost, ghost echoes
  noisy: {sensors: {laser: {noise_std: 0.01}}, simulation: {image_noise_px: 0.5}}
  noisy_filtered: {sensors: {laser: {noise_std: 0.01}, camera: {feature_filter_hz: 1.0}},
                   simulation: {image_noise_px: 0.5}}                # the same, features at 1 Hz
  latency_3: {simulation: {latency_steps: 3}}                        # measurements 30 ms old
  rate_limited: {simulation: {rate_limits: {v: 0.5, omega: 1.0, q1dot: 2.0, q5dot: 2.0}}}  # per s
  detection: {sensors: {camera: {features: detection, frame_rate_hz: 30.0, image_blur_px: 0.7,
                                 image_grey_noise: 3.0, max_jump_px: 20.0}}}  # from pixels, 30 Hz
