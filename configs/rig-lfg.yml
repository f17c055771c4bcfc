%YAML:1.0
---
format: spinstrike-rig
version: 1
units: "lengths cm (t_cam_from_world_cm), times ms, pixels (OpenCV); x_cam = R x_world + t"
cameras:
   -
      name: "22276213"
      image_width: 1280
      image_height: 1024
      K: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 1.2710662600000001e+03, 0., 6.3880234599999994e+02, 0.,
             1.2744405999999999e+03, 5.0783008000000001e+02, 0., 0., 1. ]
      D: !!opencv-matrix
         rows: 1
         cols: 5
         dt: d
         data: [ -2.4749160200000000e-01, 1.2790046799999999e+00,
             3.3797770500000000e-05, 2.3088556800000002e-06,
             -7.7211338600000001e+00 ]
      R_cam_from_world: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ -7.4746272319177776e-01, 6.6423248900218468e-01,
             -9.7302616971553374e-03, 3.1854167869420352e-01,
             3.4552542990346902e-01, -8.8269098569357907e-01,
             -5.8294997759105471e-01, -6.6287810179850248e-01,
             -4.6985311085764137e-01 ]
      t_cam_from_world_cm: !!opencv-matrix
         rows: 3
         cols: 1
         dt: d
         data: [ -1.1272398974005687e+02, -6.5136753723267617e+01,
             5.0079714864482918e+02 ]
      time_offset_ms: 0.
   -
      name: "22276209"
      image_width: 1280
      image_height: 1024
      K: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 1.2840191400000001e+03, 0., 6.3104666899999995e+02, 0.,
             1.2881293700000001e+03, 5.5362798599999996e+02, 0., 0., 1. ]
      D: !!opencv-matrix
         rows: 1
         cols: 5
         dt: d
         data: [ -2.0069138000000000e-01, -4.6606790000000002e-02,
             4.3648999999999997e-03, -1.1525699999999999e-03,
             8.0325120000000005e-01 ]
      R_cam_from_world: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ -6.1622972333523773e-01, -7.7627678327492433e-01,
             -1.3287318701119655e-01, -3.5705885836243878e-01,
             4.2575331961917073e-01, -8.3141029732507410e-01,
             7.0197571164755279e-01, -4.6489618903750152e-01,
             -5.3953835236739145e-01 ]
      t_cam_from_world_cm: !!opencv-matrix
         rows: 3
         cols: 1
         dt: d
         data: [ 1.7244456958742040e+02, -1.0613893917231199e+02,
             4.8402382752893794e+02 ]
      time_offset_ms: 0.
   -
      name: "22276216"
      image_width: 1280
      image_height: 1024
      K: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 1.2928746500000000e+03, 0., 6.3850650900000005e+02, 0.,
             1.2925910500000000e+03, 5.3306574799999999e+02, 0., 0., 1. ]
      D: !!opencv-matrix
         rows: 1
         cols: 5
         dt: d
         data: [ -2.6080104500000001e-01, 8.9128462200000003e-01,
             4.4974601600000002e-03, 6.7156366999999995e-04,
             -3.4237044999999999e+00 ]
      R_cam_from_world: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 6.2594047277431208e-01, -7.5391769865646407e-01,
             -1.9951598481227373e-01, -4.8707049935031910e-01,
             -1.7812268833947359e-01, -8.5500563539742214e-01,
             6.0906555739567259e-01, 6.3236098199624846e-01,
             -4.7870526970468902e-01 ]
      t_cam_from_world_cm: !!opencv-matrix
         rows: 3
         cols: 1
         dt: d
         data: [ 7.1204135506604715e+01, -6.3418491894148943e+00,
             3.6411341690132929e+02 ]
      time_offset_ms: 0.
notes:
   - "import-rig: 3 cameras; source unit m (100 cm), spinstrike stereo.yml always cm"
   - "world_from_source (X = R x_src_cm + t_cm, R row by row, t cm): -1 0 0 0 -1 0 0 0 1 39.6 36.6 0"
   - "22276213 (ros): data/real/lfg-launcher/cameras/22276213_calibration.yaml: ROS camera_info YAML (camera_matrix, distortion_coefficients), pose rotation_matrix, translation, lengths x 100 cm"
   - "22276209 (ros): data/real/lfg-launcher/cameras/22276209_calibration.yaml: ROS camera_info YAML (camera_matrix, distortion_coefficients), pose rotation_matrix, translation, lengths x 100 cm"
   - "22276216 (ros): data/real/lfg-launcher/cameras/22276216_calibration.yaml: ROS camera_info YAML (camera_matrix, distortion_coefficients), pose rotation_matrix, translation, lengths x 100 cm"
provenance:
   command: "spinstrike import-rig --camera 22276213=data/real/lfg-launcher/cameras/22276213_calibration.yaml --camera 22276209=data/real/lfg-launcher/cameras/22276209_calibration.yaml --camera 22276216=data/real/lfg-launcher/cameras/22276216_calibration.yaml \"--world-from-source=-1 0 0 0 -1 0 0 0 1 39.6 36.6 0\" --source-unit m --out configs/rig-lfg.yml --quiet"
   project_version: "0.1.0"
   created_utc: "2026-12-24T03:03:47Z"
   inputs:
      -
         path: "data/real/lfg-launcher/cameras/22276213_calibration.yaml"
         fnv1a64: b86eb8390658097f
      -
         path: "data/real/lfg-launcher/cameras/22276209_calibration.yaml"
         fnv1a64: "639d15e6870aeb34"
      -
         path: "data/real/lfg-launcher/cameras/22276216_calibration.yaml"
         fnv1a64: "2355d13b2cdfdbc1"
