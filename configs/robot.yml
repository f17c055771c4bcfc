%YAML:1.0
---
# The robot arm of Sun et al. 2024 (§2.1, §4) as spinstrike models it. The paper gives
# the swing radius window (40-50 cm), the hitting plane (y = -42 cm), the swing start
# (30 deg behind the plane) and its total (120 deg); every other value is an assumption,
# reasoned in docs/kinematics.md. Units: cm, deg, deg/s, deg/s^2, ms.
format: spinstrike-robot
version: 1
description: "Sun et al. 2024 arm; unpublished values assumed (docs/kinematics.md)"
provenance:
  command: "hand-written (docs/kinematics.md)"
  project_version: "0.1.0"
  inputs: []
hitting_plane_y_cm: -42          # paper: y_hp = -42 (Joint-0's rail lies in this plane)
rail:                            # Joint-0 slide along X (assumed travel)
  x_cm: [ -130, 90 ]
swing_radius:                    # paper: 40-50 cm is appropriate
  range_cm: [ 40, 50 ]
  preferred_cm: 40               # assumed: the slowest racket the window allows (docs/strike.md "Swing speed")
arm:                             # Joints 2-4, planar (assumed lengths and limits)
  joint2_height_cm: 20           # Joint-2 centre above the table surface
  joint2_offset_cm: 0            # radial offset of Joint-2 from the Joint-1 axis
  l2_cm: 25
  l3_cm: 25
  l4_cm: 20                      # wrist to racket centre (handle + half the blade)
  theta2_deg: [ -90, 150 ]
  theta3_deg: [ -160, 160 ]
  theta4_deg: [ -160, 160 ]
  elbow: up
swing:                           # Joint-1, trapezoidal point-to-point
  start_behind_deg: 30           # paper
  total_deg: 120                 # paper
  max_speed_deg_s: 350           # assumed, measured choice: 2.4 m/s racket at r = 40 cm; the success window
                                 # of tilt grows as the racket slows (docs/strike.md "Swing speed")
  max_accel_deg_s2: 12250        # assumed: reaches the plane (30 deg) exactly 100 ms after the start, the
                                 # refined predictor's commit deadline (50 ms accelerating, 50 ms cruising)
  latency_ms: 20                 # from a frame's exposure to the motor command it leads to (assumed budget,
                                 # docs/kinematics.md "Latency"): half a 4 ms exposure 2, readout and transfer
                                 # of a 1280x1024 frame 8, detection, triangulation and plan 2, the command to the
                                 # drives and their cycle 4, margin 4. The swing starts no earlier than this after
                                 # the frame its plan comes from.
tilt_deg: [ -45, 45 ]            # Joint-5 limits (assumed)
joints:                          # the posture joints on their way to the striking posture (assumed values)
  rail_speed_cm_s: 200           # Joint-0: a belt-driven linear axis
  arm_speed_deg_s: 360           # Joints 2-4, each
  tilt_speed_deg_s: 600          # Joint-5 (wrist)
  home:                          # where the arm waits for the next ball
    rail_x_cm: -40               # the racket over the table's centre line at the preferred radius
    z_cm: 20
    tilt_deg: 0
