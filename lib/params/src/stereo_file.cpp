// stereo.yml load/save and its derived keys (spinstrike_params). E, F, R1, R2, P1, P2 and Q
// follow from the others: written always, derived on load when a file lacks them.
#include <opencv2/calib3d.hpp>

#include "spinstrike/params.hpp"

namespace spinstrike {

void CompleteStereoCalibration(StereoCalibration& c) {
  const cv::Mat t = c.T.reshape(1, 3);
  const cv::Mat tx = (cv::Mat_<double>(3, 3) << 0, -t.at<double>(2), t.at<double>(1), t.at<double>(2), 0,
                      -t.at<double>(0), -t.at<double>(1), t.at<double>(0), 0);
  c.E = tx * c.R;
  c.F = c.K2.inv().t() * c.E * c.K1.inv();
  c.F /= c.F.at<double>(2, 2) != 0.0 ? c.F.at<double>(2, 2) : 1.0;
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, cv::Size(c.image_width, c.image_height), c.R, c.T, c.R1, c.R2, c.P1,
                    c.P2, c.Q, cv::CALIB_ZERO_DISPARITY, 0.0);
}

Status SaveStereoCalibration(const std::string& path, const StereoCalibration& c) {
  return WriteParamFile(path, kStereoFormat, kStereoVersion, [&](cv::FileStorage& fs) {
    fs << "units" << "lengths cm (T, t_world_cm, P2 and Q translations), pixels, angles deg";
    fs << "image_width" << c.image_width << "image_height" << c.image_height;
    fs << "K1" << c.K1 << "D1" << c.D1 << "K2" << c.K2 << "D2" << c.D2;
    fs << "R" << c.R << "T" << c.T << "E" << c.E << "F" << c.F;
    fs << "R1" << c.R1 << "R2" << c.R2 << "P1" << c.P1 << "P2" << c.P2 << "Q" << c.Q;
    fs << "rms_px" << c.rms_px;
    fs << "R_world" << c.R_world << "t_world_cm" << c.t_world_cm;
    if (!c.K1_sd.empty()) fs << "K1_sd" << c.K1_sd;
    if (!c.D1_sd.empty()) fs << "D1_sd" << c.D1_sd;
    if (!c.K2_sd.empty()) fs << "K2_sd" << c.K2_sd;
    if (!c.D2_sd.empty()) fs << "D2_sd" << c.D2_sd;
    if (!c.rvec_sd_deg.empty()) fs << "rvec_sd_deg" << c.rvec_sd_deg;
    if (!c.T_sd_cm.empty()) fs << "T_sd_cm" << c.T_sd_cm;
    WriteProvenance(fs, c.provenance);
  });
}

namespace {
bool IsRotation(const cv::Mat& R) {
  if (R.empty()) return false;
  const double orth = cv::norm(R * R.t() - cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF);
  return orth < 1e-6 && cv::determinant(R) > 0.0;
}
}  // namespace

Result<StereoCalibration> LoadStereoCalibration(const std::string& path) {
  auto pf = OpenParamFile(path, kStereoFormat, {kStereoVersion});
  if (!pf) return pf.error();
  const cv::FileNode root = pf->fs.root();
  NodeReader r(path);
  StereoCalibration c;
  c.image_width = r.Integer(root, "image_width", "image_width", 0, true);
  c.image_height = r.Integer(root, "image_height", "image_height", 0, true);
  if (r.ok() && (c.image_width <= 0 || c.image_height <= 0)) r.Fail("image_width", "expected positive image size");
  c.K1 = r.Matrix(root, "K1", "K1", 3, 3);
  c.K2 = r.Matrix(root, "K2", "K2", 3, 3);
  c.D1 = r.Matrix(root, "D1", "D1", -1, -1);
  c.D2 = r.Matrix(root, "D2", "D2", -1, -1);
  for (auto [m, name] : {std::pair{&c.D1, "D1"}, std::pair{&c.D2, "D2"}}) {
    if (m->empty()) continue;
    *m = m->reshape(1, 1);
    const int n = m->cols;
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      r.Fail(name, "expected 4, 5, 8, 12 or 14 distortion coefficients, got " + std::to_string(n));
  }
  c.R = r.Matrix(root, "R", "R", 3, 3);
  c.T = r.Matrix(root, "T", "T", -1, -1);
  if (!c.T.empty()) {
    if (c.T.total() != 3) r.Fail("T", "expected 3 values");
    else c.T = c.T.reshape(1, 3);
  }
  // Keys that follow from K1, D1, K2, D2, R, T and the image size (INTERFACES.md): read when
  // present, derived below when missing (files written by other tools), never required.
  c.E = r.Matrix(root, "E", "E", 3, 3, false);
  c.F = r.Matrix(root, "F", "F", 3, 3, false);
  c.R1 = r.Matrix(root, "R1", "R1", 3, 3, false);
  c.R2 = r.Matrix(root, "R2", "R2", 3, 3, false);
  c.P1 = r.Matrix(root, "P1", "P1", 3, 4, false);
  c.P2 = r.Matrix(root, "P2", "P2", 3, 4, false);
  c.Q = r.Matrix(root, "Q", "Q", 4, 4, false);
  // Not derivable, and a default would claim a quality nobody measured: required.
  if (const cv::FileNode n = root["rms_px"]; n.empty() || n.isNone())
    r.Fail("rms_px", "missing, expected the calibration's RMS reprojection error in px (it is not derived from the "
                     "other keys)");
  else
    c.rms_px = r.Number(root, "rms_px", "rms_px", 0.0, true);
  c.R_world = r.Matrix(root, "R_world", "R_world", 3, 3);
  c.t_world_cm = r.Matrix(root, "t_world_cm", "t_world_cm", -1, -1);
  if (!c.t_world_cm.empty()) {
    if (c.t_world_cm.total() != 3) r.Fail("t_world_cm", "expected 3 values");
    else c.t_world_cm = c.t_world_cm.reshape(1, 3);
  }
  if (!c.R.empty() && !IsRotation(c.R)) r.Fail("R", "expected a rotation matrix (orthonormal, det +1)");
  if (!c.R_world.empty() && !IsRotation(c.R_world)) r.Fail("R_world", "expected a rotation matrix (orthonormal, det +1)");
  for (const char* k : {"K1", "K2"}) {
    const cv::Mat& K = std::string(k) == "K1" ? c.K1 : c.K2;
    if (!K.empty() && (K.at<double>(0, 0) <= 0 || K.at<double>(1, 1) <= 0 || K.at<double>(2, 2) != 1.0))
      r.Fail(k, "expected a camera matrix with positive focal lengths and K(2,2) = 1");
  }
  c.K1_sd = r.Matrix(root, "K1_sd", "K1_sd", 3, 3, false);
  c.K2_sd = r.Matrix(root, "K2_sd", "K2_sd", 3, 3, false);
  c.D1_sd = r.Matrix(root, "D1_sd", "D1_sd", -1, -1, false);
  c.D2_sd = r.Matrix(root, "D2_sd", "D2_sd", -1, -1, false);
  c.rvec_sd_deg = r.Matrix(root, "rvec_sd_deg", "rvec_sd_deg", -1, -1, false);
  c.T_sd_cm = r.Matrix(root, "T_sd_cm", "T_sd_cm", -1, -1, false);
  if (!r.ok()) return r.ToError();
  if (c.E.empty() || c.F.empty() || c.R1.empty() || c.R2.empty() || c.P1.empty() || c.P2.empty() || c.Q.empty()) {
    // Only the missing keys are filled: the ones in the file are kept as written. (Fresh
    // matrices: OpenCV writes into an output's buffer when it has the right size.)
    StereoCalibration derived;
    derived.image_width = c.image_width;
    derived.image_height = c.image_height;
    derived.K1 = c.K1.clone();
    derived.D1 = c.D1.clone();
    derived.K2 = c.K2.clone();
    derived.D2 = c.D2.clone();
    derived.R = c.R.clone();
    derived.T = c.T.clone();
    try {
      CompleteStereoCalibration(derived);
    } catch (const cv::Exception& e) {
      return Error{path + ": E, F, R1, R2, P1, P2, Q: missing and cannot be derived from K1, D1, K2, D2, R, T (" +
                   e.err + ")"};
    }
    for (auto [mine, from] : {std::pair{&c.E, &derived.E}, {&c.F, &derived.F}, {&c.R1, &derived.R1},
                              {&c.R2, &derived.R2}, {&c.P1, &derived.P1}, {&c.P2, &derived.P2}, {&c.Q, &derived.Q}})
      if (mine->empty()) *mine = *from;
  }
  return c;
}

}  // namespace spinstrike
