%YAML:1.0
---
# The paper's scenario with ball-to-ball variation: every throw draws its own drag,
# Magnus, restitution and friction constants (docs/simulator.md: the spreads and where they
# come from). Everything else as configs/paper-scenario.yml.
format: spinstrike-scenario
version: 1
description: "Sun et al. 2024 launcher scenario, per-throw ball and table constants"
seed: 1
throws: 300
hitting_plane_y_cm: -42
after_plane_ms: 150
gap_ms: { dist: uniform, min: 600, max: 1000 }
min_visible_frames: 15
ball:
  radius_mm: 20
  mass_g: 2.7
  gravity_mps2: 9.81
  k_drag_per_m: 0.14
  k_magnus_per_rad: 0.002
  spin_decay_per_s: 0.005
# Per-throw constants (normal around the values above, sd's): k_D from fit-physics's
# ball-to-ball spread on the 355 real lfg flights (0.0109 around 0.146, 7.5 %); k_M 15 %
# (the real per-flight k_M spread, 0.00085, is an upper bound that holds the launcher's
# spin variation, which the profiles already draw); e and mu from the range of published
# values (PHYSICS.md: e 0.88-0.95, mu 0.20-0.25), as the real flights cannot separate them.
ball_to_ball:
  k_drag_sd_per_m: 0.0105
  k_magnus_sd_per_rad: 0.0003
  restitution_sd: 0.02
  friction_sd: 0.02
table:
  restitution: 0.9
  friction: 0.25
  floor_below_cm: 76
integrator:
  step_ms: 0.5
launcher:
  x_cm: { dist: normal, mean: 0, sd: 3 }
  y_cm: 300
  z_cm: 40
  profiles:
    - spin: top
      weight: 1
      elevation_deg: { dist: choice, values: [ 11, 14.2, 17.4 ] }
      speed_cm_s: { dist: normal, mean: 720, sd: 25 }
      spin_rev_s: { dist: normal, mean: 40, sd: 6, min: 10 }
      azimuth_deg: { dist: normal, mean: 0, sd: 1.5 }
      # Spin-axis tilt sd measured on the real MPI launcher (fit-physics spins, docs/simulator.md):
      # sidespin 5.1 deg (15 flights), gyro 2.6 deg (8 flights with the bounce).
      spin_axis_jitter_deg: { dist: normal, mean: 0, sd: 5 }
      spin_gyro_jitter_deg: { dist: normal, mean: 0, sd: 2.5 }
    - spin: back
      weight: 1
      elevation_deg: { dist: choice, values: [ 8, 9.6, 11.2 ] }
      speed_cm_s: { dist: normal, mean: 640, sd: 20 }
      spin_rev_s: { dist: normal, mean: 35, sd: 6, min: 10 }
      azimuth_deg: { dist: normal, mean: 0, sd: 1.5 }
      # Measured: sidespin 2.5 deg (14 flights), gyro 0.8 deg (5 flights with the bounce).
      spin_axis_jitter_deg: { dist: normal, mean: 0, sd: 2.5 }
      spin_gyro_jitter_deg: { dist: normal, mean: 0, sd: 1 }
cameras:
  image_width: 1280
  image_height: 1024
  fps: 60
  right_time_offset_ms: 0
  exposure_ms: 4
  left:
    fx: 1105.0
    fy: 1103.5
    cx: 643.2
    cy: 509.7
    distortion: [ -0.12, 0.08, 0.0005, -0.0003, 0.0 ]
    position_cm: [ -50, -200, 150 ]
    look_at_cm: [ 0, 160, 0 ]
  right:
    fx: 1098.2
    fy: 1097.1
    cx: 636.4
    cy: 515.1
    distortion: [ -0.11, 0.07, -0.0004, 0.0002, 0.0 ]
    position_cm: [ 50, -200, 150 ]
    look_at_cm: [ 0, 160, 0 ]
noise:
  pixel_sd_px: 0.3
  radius_sd_px: 0.2
  dropout_prob: 0.01
  false_detection_prob: 0.005
