%YAML:1.0
---
# The frame-level study's "background, any colour" config (docs/vision.md "Real
# backgrounds"): no colour box, only what differs from the learned background.
format: spinstrike-detector
version: 1
hsv: {hue_min_deg: 0, hue_max_deg: 360, sat_min: 0, sat_max: 255, val_min: 0, val_max: 255}
size: {min_radius_px: 2.5, max_radius_px: 40}
background: {model: median, frames: 15, threshold: 20, spread_factor: 2}
