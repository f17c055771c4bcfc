%YAML:1.0
---
# The paper's scenario (configs/paper-scenario.yml: launcher, ball, table, the 60 fps stereo
# pair) watched in addition by three free-running cameras placed like the real lfg rig
# (data/real/lfg-launcher, configs/rig-lfg.yml): two behind the launcher at the sides, one
# behind the robot, ~170 Hz each on its own clock. simulate writes their camera_detections.csv
# and rig.yml (time_offset_ms 0: the offsets are to be estimated) and the truth beside them
# (camera_truth.csv, camera_truth_positions.csv). Few throws, so it runs in seconds.
# Units: cm, cm/s, ms, deg, px; spin in rev/s. Keys and conventions: docs/simulator.md,
# "Free-running cameras".
format: spinstrike-scenario
version: 1
description: "Sun et al. 2024 launcher scenario with three free-running cameras placed like the lfg rig"
seed: 1
throws: 20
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
  pixel_sd_px: 0.5
  radius_sd_px: 0.2
  dropout_prob: 0.01
  false_detection_prob: 0.005
# Three cameras not triggered together (docs/simulator.md, "Free-running cameras"): frame k of
# a camera is exposed (centre) at the true time phase_ms + k * 1000 / fps and stamped
# t_ms = true time - time_offset_ms + N(0, jitter_ms), i.e. true time = t_ms + time_offset_ms,
# rig.yml's convention. Centres: the real lfg cameras' (table frame, cm), all looking at the
# table centre; 1280x1024, f ~1270 px as the real ones, milder distortion.
free_running_cameras:
  - name: far_right
    fps: 170
    time_offset_ms: 0
    jitter_ms: 0.05
    phase_ms: 0
    fx: 1271.1
    fy: 1274.4
    cx: 638.8
    cy: 507.8
    distortion: [ -0.10, 0.12, 0.0002, -0.0001, 0.0 ]
    position_cm: [ 228, 429, 177 ]
    look_at_cm: [ 0, 137, 0 ]
  - name: far_left
    fps: 165
    time_offset_ms: -4.5
    jitter_ms: 0.05
    phase_ms: 1.7
    fx: 1268.3
    fy: 1270.9
    cx: 642.5
    cy: 515.2
    distortion: [ -0.09, 0.10, -0.0003, 0.0002, 0.0 ]
    position_cm: [ -271, 404, 196 ]
    look_at_cm: [ 0, 137, 0 ]
  - name: near_left
    fps: 175
    time_offset_ms: 2.0
    jitter_ms: 0.05
    phase_ms: 3.1
    fx: 1273.6
    fy: 1275.0
    cx: 636.1
    cy: 510.4
    distortion: [ -0.11, 0.13, 0.0001, 0.0003, 0.0 ]
    position_cm: [ -269, -178, 183 ]
    look_at_cm: [ 0, 137, 0 ]
