%YAML:1.0
---
# The strike judge's racket and aim, and the error sizes of the "truth + error" predictor
# (docs/strike.md). Ball and table come from the scenario. Units: cm, ms, 1/s.
format: spinstrike-strike
version: 1
description: "default racket model, aim and paper-sized prediction errors"
provenance:
  command: "hand-written (docs/strike.md)"
  project_version: "0.1.0"
  inputs: []
racket:
  radius_cm: 7.5          # blade as a disc of this radius around the racket centre (ITTF blades ~15 cm)
  restitution: 0.78       # e_r: calibration parameter (PHYSICS.md: SL code "human", 0.7-0.9)
  friction: 0.40          # mu_r: calibration parameter (PHYSICS.md: 0.3-0.6, unsourced)
contact:
  scan_step_ms: 0.25      # bracketing step of the contact search (refined by TOMS 748)
return:
  max_ms: 3000            # longest return flight integrated
  step_ms: 0.5            # RK4 step of the return flight
ideal_tilt:
  aim: "window_centre"    # tune-fuzzy's ideal: middle of the success window of tilt (most margin), or landing_target
  window_step_deg: 1      # grid of the success-window scan (edges bisected to 0.02 deg)
  target_cm: [ 0, 235 ]   # landing_target aim (x, y): y between the net-limited ~200 cm and the end line (docs/strike.md)
  scan_step_deg: 2        # bracketing grid over the robot's tilt limits
# "truth + error" predictor: Gaussian errors added to the simulator's truth. Defaults are
# the paper's test standard deviations (Tables 3 and 4); x as z (no x figure printed).
prediction_errors:
  x_sd_cm: [ 3.29, 3.70 ]   # [topspin, backspin]
  z_sd_cm: [ 3.29, 3.70 ]
  t_sd_ms: [ 8.24, 15.66 ]
  spin_sd_per_s: 0.10       # |a_z/v_y| noise (PHYSICS.md: quadratic fit over 11 samples at 60 fps)
  misclassify_prob: 0.0
