// spinstrike/stereo.hpp — the offline side of the triangulation: stereo.yml's OpenCV
// matrices (StereoCalibration, spinstrike/io.hpp) turned into the Eigen StereoGeometry of
// spinstrike/triangulation.hpp, where the method (undistortion, epipolar gate, Lindstrom
// correction, world frame), its accuracy and its real-time guarantees are described.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "spinstrike/base.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/triangulation.hpp"

namespace spinstrike {

// stereo.yml's matrices as Eigen values, checked for shape (the values are checked where
// they are used, by StereoTriangulator::Create). Errors start "stereo calibration: FIELD"
// (K1, D1, K2, D2, R, T, R_world, t_world_cm).
Result<StereoGeometry> ToStereoGeometry(const StereoCalibration& calib);

// ToStereoGeometry, then StereoTriangulator::Create.
Result<StereoTriangulator> MakeStereoTriangulator(const StereoCalibration& calib, const TriangulationOptions& options);

}  // namespace spinstrike
