%YAML:1.0
---
# The paper's fitted predictors, verbatim: Sun et al. 2024, Sect. 5, Eq. 9-12 (units cm,
# cm/s, cm/s^2, ms; az_vy11 = a_z11 / v_y11 in 1/s). x_hp is Eq. 6 (points 2 and 11).
#   Eq. 9  (z, top):  34.3083 + 0.256 z11 - 0.016 y11 + 0.028 vz11 - 0.007 vy11 - 0.379 az/vy
#   Eq. 10 (z, back): 20.423  + 0.457 z11 - 0.066 y11 + 0.058 vz11 - 0.003 vy11 - 0.26  az/vy
#   Eq. 11 (T, top):  134.079 + 0.261 z11 + 2.148 y11 + 0.006 vz11 - 0.162 vy11 - 0.334 az/vy
#   Eq. 12 (T, back): 203.368 - 1.082 z11 + 2.923 y11 + 0.06  vz11 - 0.286 vy11 + 0.124 az/vy
# The paper gives no standard errors and no physics predictor; spin "none" uses the topspin
# models. Keys: docs/predict.md.
format: spinstrike-regressors
version: 1
description: "Sun et al. 2024 Eq. 9-12, verbatim"
dataset: "Sun et al. 2024 (paper): 364/110 (z top), 369/132 (z back), 347/129 (T top), 363/136 (T back) train/test"
y_hp_cm: -42
feature_point: 11
primary: paper
none_uses: top
models:
  top:
    paper:
      z_hp: { features: [ z11, y11, vz11, vy11, az_vy11 ], coef: [ 34.3083, 0.256, -0.016, 0.028, -0.007, -0.379 ] }
      t_h: { features: [ z11, y11, vz11, vy11, az_vy11 ], coef: [ 134.079, 0.261, 2.148, 0.006, -0.162, -0.334 ] }
  back:
    paper:
      z_hp: { features: [ z11, y11, vz11, vy11, az_vy11 ], coef: [ 20.423, 0.457, -0.066, 0.058, -0.003, -0.26 ] }
      t_h: { features: [ z11, y11, vz11, vy11, az_vy11 ], coef: [ 203.368, -1.082, 2.923, 0.06, -0.286, 0.124 ] }
