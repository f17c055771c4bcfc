#include <algorithm>
#include <cmath>
#include <cstdio>

#include "spinstrike/io.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {

const char* ToString(CentreMethod m) {
  switch (m) {
    case CentreMethod::kSoftMoments: return "soft_moments";
    case CentreMethod::kMaskMoments: return "mask_moments";
    case CentreMethod::kEnclosingCircle: return "enclosing_circle";
  }
  return "?";
}

std::optional<CentreMethod> CentreMethodFromString(const std::string& text) {
  for (CentreMethod m : {CentreMethod::kSoftMoments, CentreMethod::kMaskMoments, CentreMethod::kEnclosingCircle})
    if (text == ToString(m)) return m;
  return std::nullopt;
}

const char* ToString(BackgroundModel m) {
  switch (m) {
    case BackgroundModel::kNone: return "none";
    case BackgroundModel::kMedian: return "median";
  }
  return "?";
}

std::optional<BackgroundModel> BackgroundModelFromString(const std::string& text) {
  for (BackgroundModel m : {BackgroundModel::kNone, BackgroundModel::kMedian})
    if (text == ToString(m)) return m;
  return std::nullopt;
}

const char* ToString(DetectStatus s) {
  switch (s) {
    case DetectStatus::kFound: return "found";
    case DetectStatus::kNoBlob: return "no_blob";
    case DetectStatus::kTooSmall: return "too_small";
    case DetectStatus::kTooLarge: return "too_large";
    case DetectStatus::kNotRound: return "not_round";
    case DetectStatus::kAtImageBorder: return "at_image_border";
    case DetectStatus::kEmptyImage: return "empty_image";
    case DetectStatus::kWrongImageType: return "wrong_image_type";
    case DetectStatus::kInvalidConfig: return "invalid_config";
    case DetectStatus::kBackgroundMismatch: return "background_mismatch";
    case DetectStatus::kInternalError: return "internal_error";
  }
  return "?";
}

namespace {

// Records the violations of DetectorOptions's constraints into `r`.
void CheckConfig(const DetectorOptions& c, NodeReader& r) {
  auto range = [&r](double v, double lo, double hi, const char* key) {
    if (!(v >= lo && v <= hi)) {
      char msg[128];
      std::snprintf(msg, sizeof msg, "expected a value in [%g, %g], got %g", lo, hi, v);
      r.Fail(key, msg);
    }
  };
  range(c.hue_min_deg, 0, 360, "hsv.hue_min_deg");
  range(c.hue_max_deg, 0, 360, "hsv.hue_max_deg");
  range(c.sat_min, 0, 255, "hsv.sat_min");
  range(c.sat_max, 0, 255, "hsv.sat_max");
  range(c.val_min, 0, 255, "hsv.val_min");
  range(c.val_max, 0, 255, "hsv.val_max");
  if (c.sat_min > c.sat_max) r.Fail("hsv.sat_min", "greater than hsv.sat_max");
  if (c.val_min > c.val_max) r.Fail("hsv.val_min", "greater than hsv.val_max");
  if (!(c.min_radius_px >= 1.0)) r.Fail("size.min_radius_px", "expected >= 1 px");
  if (!(c.max_radius_px <= 200.0)) r.Fail("size.max_radius_px", "expected <= 200 px");
  if (!(c.min_radius_px <= c.max_radius_px)) r.Fail("size.min_radius_px", "greater than size.max_radius_px");
  range(c.min_fill, 0, 1, "shape.min_fill");
  range(c.max_elongation, 1, 20, "shape.max_elongation");
  range(c.roi_radius_factor, 1, 20, "roi.radius_factor");
  range(c.roi_margin_px, 0, 500, "roi.margin_px");
  range(c.roi_max_margin_px, 0, 1000, "roi.max_margin_px");
  range(c.search_step_px, 0, 16, "search.step_px");
  range(c.max_candidates, 1, 64, "search.max_candidates");
  range(c.max_missed_frames, 0, 1000, "tracker.max_missed_frames");
  range(c.background_frames, 1, 255, "background.frames");
  range(c.background_span_frames, 1, 1000000, "background.span_frames");
  range(c.background_threshold, 1, 255, "background.threshold");
  range(c.background_spread_factor, 0, 20, "background.spread_factor");
}

}  // namespace

Violations DetectorOptions::Validate() const {
  NodeReader r("detector options");
  CheckConfig(*this, r);
  return r.problems();
}

int DetectorOptions::SearchStep() const {
  if (search_step_px > 0) return search_step_px;
  // A disc of radius r holds a sample of a grid of step s when r >= s / sqrt(2); one pixel
  // of the edge may fail the threshold, hence r - 1.
  const int step = static_cast<int>(std::floor(std::sqrt(2.0) * (min_radius_px - 1.0)));
  return std::clamp(step, 1, 8);
}

Result<DetectorOptions> LoadDetectorOptions(const std::string& path) {
  auto pf = OpenParamFile(path, kDetectorFormat, {kDetectorVersion});
  if (!pf) return pf.error();
  const cv::FileNode root = pf->fs.root();
  NodeReader r(path);
  DetectorOptions c;
  r.RejectUnknownKeys(root, "", {"format", "version", "description", "provenance", "hsv", "size", "shape",
                                  "centre_method", "roi", "search", "tracker", "background"});
  const cv::FileNode hsv = root["hsv"];
  r.RejectUnknownKeys(hsv, "hsv", {"hue_min_deg", "hue_max_deg", "sat_min", "sat_max", "val_min", "val_max"});
  c.hue_min_deg = r.Number(hsv, "hue_min_deg", "hsv.hue_min_deg", c.hue_min_deg);
  c.hue_max_deg = r.Number(hsv, "hue_max_deg", "hsv.hue_max_deg", c.hue_max_deg);
  c.sat_min = r.Integer(hsv, "sat_min", "hsv.sat_min", c.sat_min);
  c.sat_max = r.Integer(hsv, "sat_max", "hsv.sat_max", c.sat_max);
  c.val_min = r.Integer(hsv, "val_min", "hsv.val_min", c.val_min);
  c.val_max = r.Integer(hsv, "val_max", "hsv.val_max", c.val_max);
  const cv::FileNode size = root["size"];
  r.RejectUnknownKeys(size, "size", {"min_radius_px", "max_radius_px"});
  c.min_radius_px = r.Number(size, "min_radius_px", "size.min_radius_px", c.min_radius_px);
  c.max_radius_px = r.Number(size, "max_radius_px", "size.max_radius_px", c.max_radius_px);
  const cv::FileNode shape = root["shape"];
  r.RejectUnknownKeys(shape, "shape", {"min_fill", "max_elongation"});
  c.min_fill = r.Number(shape, "min_fill", "shape.min_fill", c.min_fill);
  c.max_elongation = r.Number(shape, "max_elongation", "shape.max_elongation", c.max_elongation);
  const std::string method = r.Text(root, "centre_method", "centre_method", ToString(c.centre_method));
  if (auto m = CentreMethodFromString(method)) {
    c.centre_method = *m;
  } else {
    r.Fail("centre_method", "unknown method '" + method + "' (expected soft_moments, mask_moments or enclosing_circle)");
  }
  const cv::FileNode roi = root["roi"];
  r.RejectUnknownKeys(roi, "roi", {"radius_factor", "margin_px", "max_margin_px", "full_frame_fallback"});
  c.roi_radius_factor = r.Number(roi, "radius_factor", "roi.radius_factor", c.roi_radius_factor);
  c.roi_margin_px = r.Number(roi, "margin_px", "roi.margin_px", c.roi_margin_px);
  c.roi_max_margin_px = r.Number(roi, "max_margin_px", "roi.max_margin_px", c.roi_max_margin_px);
  c.full_frame_fallback = r.Integer(roi, "full_frame_fallback", "roi.full_frame_fallback", c.full_frame_fallback ? 1 : 0) != 0;
  const cv::FileNode search = root["search"];
  r.RejectUnknownKeys(search, "search", {"step_px", "max_candidates"});
  c.search_step_px = r.Integer(search, "step_px", "search.step_px", c.search_step_px);
  c.max_candidates = r.Integer(search, "max_candidates", "search.max_candidates", c.max_candidates);
  const cv::FileNode tracker = root["tracker"];
  r.RejectUnknownKeys(tracker, "tracker", {"max_missed_frames"});
  c.max_missed_frames = r.Integer(tracker, "max_missed_frames", "tracker.max_missed_frames", c.max_missed_frames);
  const cv::FileNode background = root["background"];
  r.RejectUnknownKeys(background, "background", {"model", "frames", "span_frames", "threshold", "spread_factor"});
  const std::string model = r.Text(background, "model", "background.model", ToString(c.background_model));
  if (auto m = BackgroundModelFromString(model)) {
    c.background_model = *m;
  } else {
    r.Fail("background.model", "unknown model '" + model + "' (expected none or median)");
  }
  c.background_frames = r.Integer(background, "frames", "background.frames", c.background_frames);
  c.background_span_frames = r.Integer(background, "span_frames", "background.span_frames", c.background_span_frames);
  c.background_threshold = r.Number(background, "threshold", "background.threshold", c.background_threshold);
  c.background_spread_factor =
      r.Number(background, "spread_factor", "background.spread_factor", c.background_spread_factor);
  if (r.ok()) CheckConfig(c, r);  // ranges only once the types are right
  if (!r.ok()) return r.ToError();
  return c;
}

Status SaveDetectorConfig(const std::string& path, const DetectorOptions& c, const Provenance* provenance) {
  if (Violations v = c.Validate(); !v.empty()) return ViolationError(path, v);
  return WriteParamFile(path, kDetectorFormat, kDetectorVersion, [&c, provenance](cv::FileStorage& fs) {
    if (provenance) WriteProvenance(fs, *provenance);
    fs << "hsv" << "{" << "hue_min_deg" << c.hue_min_deg << "hue_max_deg" << c.hue_max_deg << "sat_min" << c.sat_min
       << "sat_max" << c.sat_max << "val_min" << c.val_min << "val_max" << c.val_max << "}";
    fs << "size" << "{" << "min_radius_px" << c.min_radius_px << "max_radius_px" << c.max_radius_px << "}";
    fs << "shape" << "{" << "min_fill" << c.min_fill << "max_elongation" << c.max_elongation << "}";
    fs << "centre_method" << ToString(c.centre_method);
    fs << "roi" << "{" << "radius_factor" << c.roi_radius_factor << "margin_px" << c.roi_margin_px << "max_margin_px"
       << c.roi_max_margin_px << "full_frame_fallback" << (c.full_frame_fallback ? 1 : 0) << "}";
    fs << "search" << "{" << "step_px" << c.search_step_px << "max_candidates" << c.max_candidates << "}";
    fs << "tracker" << "{" << "max_missed_frames" << c.max_missed_frames << "}";
    fs << "background" << "{" << "model" << ToString(c.background_model) << "frames" << c.background_frames
       << "span_frames" << c.background_span_frames << "threshold" << c.background_threshold << "spread_factor"
       << c.background_spread_factor << "}";
  });
}

}  // namespace spinstrike
