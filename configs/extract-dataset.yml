%YAML:1.0
---
# Settings of `spinstrike extract-dataset` (the defaults; every key optional). Units: cm,
# cm/s, cm/s^2, ms, px; k_D in 1/m. Rules and measured figures: docs/dataset.md.
format: spinstrike-extract
version: 1
y_hp_cm: -42                 # hitting plane (--y-hp overrides)
k_drag_per_m: 0.14           # drag-only model, the paper's K_m (PHYSICS.md; fit it: fit-regressors)
gravity_m_s2: 9.81
ball_radius_cm: 2
features:
  point: 11                  # features at the paper's 11th point
  window: 11                 # fit over points point-window+1 .. point
  # method: drag_model or polynomial
  method: "drag_model"
  order: 2                   # polynomial only
spin:
  threshold_sigmas: 4        # |a_z / sd(a_z)| below this: none
  min_abs_cm_s2: 60          # and |a_z| below this: none (model-error floor)
  min_points: 8
stereo:
  pixel_sd_px: 0.3           # detector centre noise per axis
  epipolar_sigmas: 5         # reject pairs whose Sampson distance exceeds 5 sigma
  epipolar_threshold_px: 0   # > 0 overrides the threshold in px
rig_points:                  # --camera-method causal and the runtime's UpdateCamera (docs/rig.md)
  point_rate_hz: 60          # the points' grid on the rig clock (the predictors' frame rate)
  max_gap_ms: 35             # a camera's two frames around a grid time at most this far apart (frames drop)
  max_wait_ms: 10            # a grid time is decided at the latest this long after it
  gate_px: 6                 # a camera farther than this from the point is not used
segmentation:
  max_gap_ms: 100
  gate_cm: 10
  gate_cm_per_s: 300
  max_speed_cm_s: 2500
  new_launch_dy_cm: 100
  min_points: 5
  max_points: 4096
  bounce_max_z_cm: 10
labels:
  points_each_side: 3
report:
  plot_throws: 3
