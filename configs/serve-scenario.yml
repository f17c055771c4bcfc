%YAML:1.0
---
# Served balls: the paper's rig and ball, with the launcher low behind the far end line
# serving as a player does: the first bounce on the launcher's half, the second on the
# robot's, then the hitting plane (serve: 1, docs/simulator.md). Placed and paced like
# the recorded real launcher of data/real/lfg-launcher (launch 15-20 cm above the table
# ~85 cm behind its end line, 4-6 m/s). Everything else as configs/paper-scenario.yml.
format: spinstrike-scenario
version: 1
description: "served balls (first bounce on the launcher's half), the paper's rig"
serve: 1
seed: 1
throws: 300
hitting_plane_y_cm: 20     # 20 cm inside the end line, as for the recorded real flights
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
table:
  restitution: 0.9
  friction: 0.25
  floor_below_cm: 76
integrator:
  step_ms: 0.5
launcher:
  x_cm: { dist: normal, mean: 0, sd: 3 }
  y_cm: 355
  z_cm: 18
  profiles:
    - spin: top
      weight: 1
      elevation_deg: { dist: uniform, min: 14, max: 22 }
      speed_cm_s: { dist: normal, mean: 520, sd: 25 }
      spin_rev_s: { dist: normal, mean: 30, sd: 6, min: 10 }
      azimuth_deg: { dist: normal, mean: 0, sd: 1.5 }
      spin_axis_jitter_deg: { dist: normal, mean: 0, sd: 5 }
      spin_gyro_jitter_deg: { dist: normal, mean: 0, sd: 2.5 }
    - spin: back
      weight: 1
      elevation_deg: { dist: uniform, min: 18, max: 24 }
      speed_cm_s: { dist: normal, mean: 460, sd: 25 }
      spin_rev_s: { dist: normal, mean: 15, sd: 4, min: 3 }
      azimuth_deg: { dist: normal, mean: 0, sd: 1.5 }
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
