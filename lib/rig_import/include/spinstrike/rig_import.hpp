// spinstrike/rig_import.hpp — cameras' calibrations as other tools publish them, read into
// the project's rig types (spinstrike import-rig). Offline: OpenCV FileStorage, and yaml-cpp
// for YAML OpenCV's parser rejects; kept out of spinstrike_params so a robot program that
// loads its parameter folder does not link a second YAML parser.
#pragma once

#include <string>

#include "spinstrike/base.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/triangulation.hpp"

namespace spinstrike {

// One camera's calibration as other tools publish it (import-rig, INTERFACES.md,
// docs/rig.md), in the source's world frame, lengths converted to cm:
//  - a ROS camera_info-style YAML (`camera_matrix`, `distortion_coefficients` as
//    {rows, cols, data}, `image_width/height`; the pose, where given, `rotation_matrix` and
//    `translation`: x_cam = R x_src + t), also what OpenCV's calibration sample writes;
//  - an OpenCV FileStorage file with `K`, `D`, `image_width/height` (and the pose as `R` or
//    `rvec` plus `T` or `tvec`, source to camera);
//  - OpenCV's stereo_calib output: `M1`/`D1` (camera 1, at the source origin; `#1`, the
//    default) or, with `#2` after the file names, `M2`/`D2` at the pose `R`, `T` (camera 1 to
//    camera 2, as cv::stereoCalibrate); `image_width/height` must be added (stereo_calib
//    does not write them);
//  - the project's stereo.yml (`#left`, the default, or `#right`; its frame is the table
//    frame, lengths cm whatever source_unit_cm says).
// Several files joined by `,` are read as one (stereo_calib's intrinsics.yml,extrinsics.yml):
// each key from the first file that has it. YAML that OpenCV's parser rejects (PyYAML's
// unindented block lists) is read with yaml-cpp. Without a pose in the file the camera is at
// the source origin. `source_unit_cm` converts the source's lengths (translation, T, tvec)
// to cm (100 for metres, ROS's unit). Rotations must be orthonormal to 1e-4 and are then
// made exact. Errors name the file and the key; all problems of one spec in one Error.
struct ImportedCamera {
  RigCamera camera;         // named `name`, pose in the source frame (cm), time_offset_ms 0
  std::string source_kind;  // "ros", "opencv", "opencv-stereo_calib", "spinstrike-stereo"
  std::string detail;       // one line: the files, the keys read, where the pose came from
};
Result<ImportedCamera> ImportCameraCalibration(const std::string& spec, const std::string& name, double source_unit_cm);
}  // namespace spinstrike
