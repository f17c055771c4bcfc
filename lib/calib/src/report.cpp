// The calibration report: calibration.md with the per-view table, uncertainty and plots.
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "spinstrike/calib.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike::calib {

Status WriteCalibrationReport(const std::string& dir, const ReportInputs& in) {
  using report::Fixed;
  if (!in.summary) return Error{"report: no calibration summary"};
  const CalibrationSummary& s = *in.summary;
  const StereoCalibration& c = s.calibration;
  if (auto st = EnsureDirectory(dir); !st) return st;
  report::Markdown md;
  md.Heading(1, "Stereo calibration");
  md.Paragraph(s.BriefReport() + ".");
  md.Paragraph(
      "RMS convention (OpenCV's cv::stereoCalibrate): sqrt(sum over every corner of both images of "
      "(du^2 + dv^2) / number of corners in both images). Per-camera RMS uses one image's corners.");
  if (!in.settings.empty()) {
    md.Heading(2, "Settings");
    md.Bullets(in.settings);
  }

  md.Heading(2, "Result");
  auto sd = [](const cv::Mat& m, int r, int col, int d) { return m.empty() ? std::string("—") : Fixed(m.at<double>(r, col), d); };
  std::vector<std::vector<std::string>> rows;
  const cv::Mat K[2] = {c.K1, c.K2}, Ks[2] = {c.K1_sd, c.K2_sd}, D[2] = {c.D1, c.D2}, Ds[2] = {c.D1_sd, c.D2_sd};
  const char* names[4] = {"fx", "fy", "cx", "cy"};
  const int at[4][2] = {{0, 0}, {1, 1}, {0, 2}, {1, 2}};
  for (int cam = 0; cam < 2; ++cam) {
    for (int k = 0; k < 4; ++k)
      rows.push_back({cam ? "right" : "left", std::string(names[k]) + " (px)",
                      Fixed(K[cam].at<double>(at[k][0], at[k][1]), 3), sd(Ks[cam], at[k][0], at[k][1], 3)});
    const char* dn[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
    for (int k = 0; k < D[cam].cols && k < 8; ++k)
      rows.push_back({cam ? "right" : "left", dn[k], Fixed(D[cam].at<double>(0, k), 6), sd(Ds[cam], 0, k, 6)});
  }
  cv::Vec3d rvec;
  cv::Rodrigues(c.R, rvec);
  for (int k = 0; k < 3; ++k)
    rows.push_back({"stereo", std::string("rvec ") + "xyz"[k] + " (deg)", Fixed(RadToDeg(rvec[k]), 4), sd(c.rvec_sd_deg, k, 0, 4)});
  for (int k = 0; k < 3; ++k)
    rows.push_back({"stereo", std::string("T") + "xyz"[k] + " (cm)", Fixed(c.T.at<double>(k), 4), sd(c.T_sd_cm, k, 0, 4)});
  rows.push_back({"stereo", "|T| (cm)", Fixed(s.baseline_cm, 4), Fixed(s.baseline_sd_cm, 4)});
  md.Table({"camera", "parameter", "value", "sd (covariance)"}, rows);
  md.Bullets({"stereo RMS " + Fixed(c.rms_px, 4) + " px; left " + Fixed(s.rms_left_px, 4) + " px, right " +
                  Fixed(s.rms_right_px, 4) + " px",
              "per-camera initialisation (cv::calibrateCamera) RMS: left " + Fixed(s.mono_rms_left_px, 4) +
                  " px, right " + Fixed(s.mono_rms_right_px, 4) + " px",
              "rectified row error (cv::stereoRectify, corners undistorted and rectified): mean |v_left - v_right| = " +
                  Fixed(s.rectified_row_error_px, 4) + " px",
              "solver: " + s.linear_solver + ", " + std::to_string(s.iterations) + " iterations, " +
                  Fixed(s.solve_ms, 1) + " ms in total",
              "world frame: " + in.world_note});

  if (!s.cross_validation.empty()) {
    md.Heading(2, "Cross-validation");
    md.Paragraph(s.cross_validation + ": the fit repeated without some views. Range = max - min of the refits; "
                 "sd = jackknife standard deviation (leave-one-out) or half the halves' difference.");
    auto row = [](const std::string& n, const Spread& sp, int d) { return std::vector<std::string>{n, Fixed(sp.range, d), Fixed(sp.sd, d)}; };
    md.Table({"parameter", "range", "sd"},
             {row("left fx (px)", s.fx_left, 3), row("left fy (px)", s.fy_left, 3), row("right fx (px)", s.fx_right, 3),
              row("right fy (px)", s.fy_right, 3), row("baseline |T| (cm)", s.baseline, 4),
              row("rotation R (deg, angle to the full fit)", s.rotation_deg, 4)});
  }
  if (!s.warnings.empty()) {
    md.Heading(2, "Warnings");
    md.Bullets(s.warnings);
  }

  md.Heading(2, "Views");
  md.Paragraph("Outlier threshold " + Fixed(s.outlier_threshold_px, 4) +
               " px = max(median + k * 1.4826 * MAD, 1.5 * median) of the per-view RMS.");
  std::vector<std::vector<std::string>> vrows;
  for (size_t i = 0; i < s.views.size(); ++i) {
    const auto& v = s.views[i];
    std::string status = v.dropped ? "dropped" : (v.outlier ? "outlier, kept" : "used");
    vrows.push_back({std::to_string(i + 1), v.name, Fixed(v.rms_left_px, 4), Fixed(v.rms_right_px, 4), Fixed(v.rms_px, 4),
                     status, v.note});
  }
  md.Table({"#", "view", "RMS left (px)", "RMS right (px)", "RMS (px)", "status", "note"}, vrows);
  if (in.detections) {
    std::vector<std::vector<std::string>> drows;
    for (const auto& p : in.detections->pairs) {
      auto cell = [](const BoardDetection& d) {
        return d.found ? "found, spacing " + Fixed(d.spacing_px, 1) + " px, half-window " + std::to_string(d.half_window) +
                             ", " + Fixed(d.time_ms, 1) + " ms"
                       : "not found (" + Fixed(d.time_ms, 1) + " ms)";
      };
      drows.push_back({std::filesystem::path(p.files.left).filename().string(), cell(p.left),
                       std::filesystem::path(p.files.right).filename().string(), cell(p.right)});
    }
    md.Heading(2, "Detection");
    md.Table({"left", "detection", "right", "detection"}, drows);
  }

  // Plots.
  md.Heading(2, "Residuals");
  report::Plot scatter;
  scatter.title = "Corner residuals (final fit)";
  scatter.x_label = "du (px)";
  scatter.y_label = "dv (px)";
  scatter.equal_axes = true;
  for (int cam = 0; cam < 2; ++cam) {
    report::Series ser;
    ser.label = cam ? "right" : "left";
    ser.style = report::Series::Style::kPoints;
    for (const auto& e : cam ? s.residuals_right : s.residuals_left) ser.x.push_back(e.x), ser.y.push_back(e.y);
    scatter.series.push_back(ser);
  }
  if (auto st = report::WritePng(scatter, JoinPath(dir, "residuals_scatter.png")); !st) return st;
  md.Image("residuals_scatter.png", "residual scatter");

  report::Plot hist;
  hist.title = "Residual magnitude";
  hist.x_label = "|residual| (px)";
  hist.y_label = "corners";
  double hi = 0.0;
  std::vector<double> mag[2];
  for (int cam = 0; cam < 2; ++cam)
    for (const auto& e : cam ? s.residuals_right : s.residuals_left) mag[cam].push_back(std::hypot(e.x, e.y)), hi = std::max(hi, mag[cam].back());
  for (int cam = 0; cam < 2; ++cam) hist.series.push_back(report::Histogram(cam ? "right" : "left", mag[cam], 30, 0.0, hi));
  if (auto st = report::WritePng(hist, JoinPath(dir, "residuals_histogram.png")); !st) return st;
  md.Image("residuals_histogram.png", "residual histogram");

  report::Plot per_view;
  per_view.title = "RMS per view";
  per_view.x_label = "view #";
  per_view.y_label = "RMS (px)";
  report::Series used, flagged, threshold;
  used.label = "used";
  flagged.label = "outlier";
  threshold.label = "threshold";
  used.style = flagged.style = report::Series::Style::kPoints;
  for (size_t i = 0; i < s.views.size(); ++i) {
    auto& ser = s.views[i].outlier ? flagged : used;
    ser.x.push_back(double(i + 1));
    ser.y.push_back(s.views[i].rms_px);
  }
  threshold.x = {0.5, double(s.views.size()) + 0.5};
  threshold.y = {s.outlier_threshold_px, s.outlier_threshold_px};
  per_view.series.push_back(used);
  if (!flagged.x.empty()) per_view.series.push_back(flagged);
  per_view.series.push_back(threshold);
  per_view.y_min = 0.0;
  if (auto st = report::WritePng(per_view, JoinPath(dir, "rms_per_view.png")); !st) return st;
  md.Image("rms_per_view.png", "RMS per view");
  return md.Write(JoinPath(dir, "calibration.md"));
}

}  // namespace spinstrike::calib
