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
  preferred_cm: 45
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
  max_speed_deg_s: 600           # assumed: 4.7 m/s racket speed at r = 45 cm
  max_accel_deg_s2: 6000         # assumed: top speed after 100 ms, exactly at the plane
  latency_ms: 0                  # earliest swing start after point 11 (assumed)
tilt_deg: [ -45, 45 ]            # Joint-5 limits (assumed)
