%YAML:1.0
---
# Ball detector (spinstrike_vision, docs/vision.md): an orange 40 mm ball over a dark
# blue table. Hue in degrees [0, 360] (min > max wraps through 0); saturation and value
# on OpenCV's 8-bit scale.
format: spinstrike-detector
version: 1
hsv:
  hue_min_deg: 0
  hue_max_deg: 50
  sat_min: 110
  sat_max: 255
  val_min: 70
  val_max: 255
size:
  min_radius_px: 2.5
  max_radius_px: 40
shape:
  min_fill: 0.78          # blob area / enclosing disc-or-streak area
  max_elongation: 4.0     # (streak half length + radius) / radius
# centre_method: soft_moments, mask_moments or enclosing_circle
centre_method: soft_moments
roi:
  radius_factor: 3.0      # window half-size in predicted radii ...
  margin_px: 6            # ... plus this ...
  max_margin_px: 120      # ... plus the prediction's margin, capped here
  full_frame_fallback: 1
search:
  step_px: 0              # full-frame sampling step; 0 = from min_radius_px
  max_candidates: 6
tracker:
  max_missed_frames: 3
