%YAML:1.0
---
# Default fuzzy sets of the racket tilt controller (Sun et al. 2024, §4.2). The paper's
# Fig. 6 values are not published in numbers: these are our choices, reasoned in
# docs/fuzzy.md, and the starting point of `spinstrike tune-fuzzy`. The rule tables are
# the paper's Table 1 (topspin) and Table 2 (backspin) verbatim.
# Sets are trapezoids [a, b, c, d] (a triangle repeats its peak: [a, b, b, d]).
# tilt_deg: pitch of the racket normal, + opens the face (up), - closes it (down).
format: spinstrike-fuzzy
version: 1
description: "hand-chosen defaults, docs/fuzzy.md"
provenance:
  command: "hand-written (docs/fuzzy.md)"
  project_version: "0.1.0"
  inputs: []
# Predicted contact height on the hitting plane, cm. The simulated paper scenario gives
# 15..28 cm (backspin) and 24..36 cm (topspin).
z_hp_cm:
  range: [ 10, 40 ]
  sets:
    Z_L:  [ 10, 10, 15, 20 ]
    Z_ML: [ 15, 20, 20, 25 ]
    Z_M:  [ 20, 25, 25, 30 ]
    Z_MH: [ 25, 30, 30, 35 ]
    Z_H:  [ 30, 35, 40, 40 ]
# Topspin: close the face (negative tilt); T_S is the smallest closing.
# Spin strength s = |a_z/v_y| in 1/s; for pure top/backspin s = k_M * w, so with
# k_M = 0.002 the cores span 20..60 rev/s (0.25..0.75 1/s). Topspin W sets ascend in s.
topspin:
  spin_per_s:
    range: [ 0.15, 0.85 ]
    sets:
      W_S:  [ 0.15, 0.15, 0.25, 0.375 ]
      W_MS: [ 0.25, 0.375, 0.375, 0.5 ]
      W_M:  [ 0.375, 0.5, 0.5, 0.625 ]
      W_MB: [ 0.5, 0.625, 0.625, 0.75 ]
      W_B:  [ 0.625, 0.75, 0.85, 0.85 ]
  tilt_deg:
    range: [ -30, 0 ]
    sets:
      T_S:  [ -9, -3, 0, 0 ]
      T_MS: [ -15, -9, -9, -3 ]
      T_M:  [ -21, -15, -15, -9 ]
      T_MB: [ -27, -21, -21, -15 ]
      T_B:  [ -30, -30, -27, -21 ]
  rules:                                   # columns W_S, W_MS, W_M, W_MB, W_B
    - [ T_S,  T_S,  T_MS, T_MS, T_M  ]     # Z_L
    - [ T_S,  T_MS, T_MS, T_M,  T_MB ]     # Z_ML
    - [ T_MS, T_M,  T_M,  T_M,  T_MB ]     # Z_M
    - [ T_M,  T_M,  T_M,  T_MB, T_MB ]     # Z_MH
    - [ T_M,  T_MB, T_MB, T_MB, T_B  ]     # Z_H
# Backspin: open the face (positive tilt); B_S is the smallest opening.
# The paper's spin axis is the signed a_z/v_y (< 0 for backspin), so its W_S is the
# strongest backspin: on s = |a_z/v_y| the backspin W sets descend (docs/fuzzy.md).
backspin:
  spin_per_s:
    range: [ 0.15, 0.85 ]
    sets:
      W_S:  [ 0.625, 0.75, 0.85, 0.85 ]
      W_MS: [ 0.5, 0.625, 0.625, 0.75 ]
      W_M:  [ 0.375, 0.5, 0.5, 0.625 ]
      W_MB: [ 0.25, 0.375, 0.375, 0.5 ]
      W_B:  [ 0.15, 0.15, 0.25, 0.375 ]
  tilt_deg:
    range: [ 0, 40 ]
    sets:
      B_S:  [ 0, 0, 4, 12 ]
      B_MS: [ 4, 12, 12, 20 ]
      B_M:  [ 12, 20, 20, 28 ]
      B_MB: [ 20, 28, 28, 36 ]
      B_B:  [ 28, 36, 40, 40 ]
  rules:                                   # columns W_S, W_MS, W_M, W_MB, W_B
    - [ B_B,  B_MB, B_MB, B_MB, B_M  ]     # Z_L
    - [ B_MB, B_MB, B_M,  B_M,  B_M  ]     # Z_ML
    - [ B_MB, B_MB, B_M,  B_M,  B_MS ]     # Z_M
    - [ B_MB, B_M,  B_M,  B_MS, B_S  ]     # Z_MH
    - [ B_M,  B_MS, B_MS, B_S,  B_S  ]     # Z_H
