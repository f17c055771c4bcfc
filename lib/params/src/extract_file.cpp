// extract.yml: the extract-dataset settings (spinstrike_params).
#include <cmath>

#include "spinstrike/params.hpp"

namespace spinstrike {

Violations ExtractionOptions::Validate() const {
  Violations v;
  Append(&v, "segmentation.", segmentation.Validate());
  if (segmentation.max_points < features.point + 10 || segmentation.max_points > 1000000)
    v.push_back("segmentation.max_points: expected point + 10 .. 1000000");
  if (!std::isfinite(labels.y_hp_cm)) v.push_back("y_hp_cm: expected a finite number");
  if (labels.points_each_side < 2 || labels.points_each_side > 20) v.push_back("labels.points_each_side: expected 2..20");
  Append(&v, "features.", features.Validate());
  Append(&v, "spin.", spin.Validate());
  Append(&v, "stereo.", stereo.Validate());
  Append(&v, "rig_points.", rig_points.Validate());
  if (plot_throws < 0 || plot_throws > 20) v.push_back("report.plot_throws: expected 0..20");
  return v;
}

void UseExtractionOptions(const ExtractionOptions& extract, RuntimeParams* params) {
  params->features = extract.features;
  params->spin = extract.spin;
  params->spin.model = extract.features.model;  // as ExtractDataset does
  params->tracker = extract.segmentation;        // the segmentation rules, bounce height included
  params->triangulation = extract.stereo;
  params->rig_triangulation = extract.rig_points;
}

Result<ExtractionOptions> LoadExtractionOptions(const std::string& path, ExtractionOptions o) {
  auto pf = OpenParamFile(path, kExtractFormat, {kExtractVersion});
  if (!pf) return pf.error();
  const cv::FileNode root = pf->fs.root();
  NodeReader r(path);
  r.RejectUnknownKeys(root, "",
                      {"format", "version", "description", "y_hp_cm", "k_drag_per_m", "gravity_m_s2", "ball_radius_cm",
                       "features", "spin", "stereo", "rig_points", "segmentation", "labels", "report"});
  o.labels.y_hp_cm = r.Number(root, "y_hp_cm", "y_hp_cm", o.labels.y_hp_cm);
  o.features.model.k_drag_per_m = r.Number(root, "k_drag_per_m", "k_drag_per_m", o.features.model.k_drag_per_m);
  o.features.model.gravity_m_s2 = r.Number(root, "gravity_m_s2", "gravity_m_s2", o.features.model.gravity_m_s2);
  o.segmentation.ball_radius_cm = r.Number(root, "ball_radius_cm", "ball_radius_cm", o.segmentation.ball_radius_cm);
  if (cv::FileNode f = root["features"]; !f.empty()) {
    r.RejectUnknownKeys(f, "features", {"point", "window", "order", "method"});
    o.features.point = r.Integer(f, "point", "features.point", o.features.point);
    o.features.window = r.Integer(f, "window", "features.window", o.features.window);
    o.features.order = r.Integer(f, "order", "features.order", o.features.order);
    const std::string m = r.Text(f, "method", "features.method", ToString(o.features.method));
    if (!FromString(m, &o.features.method)) r.Fail("features.method", "expected drag_model or polynomial, got '" + m + "'");
  }
  if (cv::FileNode f = root["spin"]; !f.empty()) {
    r.RejectUnknownKeys(f, "spin", {"threshold_sigmas", "min_abs_cm_s2", "min_points"});
    o.spin.threshold_sigmas = r.Number(f, "threshold_sigmas", "spin.threshold_sigmas", o.spin.threshold_sigmas);
    o.spin.min_abs_cm_s2 = r.Number(f, "min_abs_cm_s2", "spin.min_abs_cm_s2", o.spin.min_abs_cm_s2);
    o.spin.min_points = r.Integer(f, "min_points", "spin.min_points", o.spin.min_points);
  }
  if (cv::FileNode f = root["stereo"]; !f.empty()) {
    r.RejectUnknownKeys(f, "stereo", {"pixel_sd_px", "epipolar_sigmas", "epipolar_threshold_px"});
    o.stereo.pixel_sd_px = r.Number(f, "pixel_sd_px", "stereo.pixel_sd_px", o.stereo.pixel_sd_px);
    o.stereo.epipolar_sigmas = r.Number(f, "epipolar_sigmas", "stereo.epipolar_sigmas", o.stereo.epipolar_sigmas);
    o.stereo.epipolar_threshold_px =
        r.Number(f, "epipolar_threshold_px", "stereo.epipolar_threshold_px", o.stereo.epipolar_threshold_px);
  }
  if (cv::FileNode f = root["rig_points"]; !f.empty()) {
    RigTriangulationOptions& g = o.rig_points;
    r.RejectUnknownKeys(f, "rig_points", {"point_rate_hz", "max_gap_ms", "max_wait_ms", "gate_px"});
    g.point_rate_hz = r.Number(f, "point_rate_hz", "rig_points.point_rate_hz", g.point_rate_hz);
    g.max_gap_ms = r.Number(f, "max_gap_ms", "rig_points.max_gap_ms", g.max_gap_ms);
    g.max_wait_ms = r.Number(f, "max_wait_ms", "rig_points.max_wait_ms", g.max_wait_ms);
    g.gate_px = r.Number(f, "gate_px", "rig_points.gate_px", g.gate_px);
  }
  if (cv::FileNode f = root["segmentation"]; !f.empty()) {
    SegmentOptions& s = o.segmentation;
    r.RejectUnknownKeys(f, "segmentation",
                        {"max_gap_ms", "gate_cm", "gate_cm_per_s", "max_speed_cm_s", "new_launch_dy_cm", "min_points",
                         "max_points", "bounce_max_z_cm"});
    s.max_gap_ms = r.Number(f, "max_gap_ms", "segmentation.max_gap_ms", s.max_gap_ms);
    s.gate_cm = r.Number(f, "gate_cm", "segmentation.gate_cm", s.gate_cm);
    s.gate_cm_per_s = r.Number(f, "gate_cm_per_s", "segmentation.gate_cm_per_s", s.gate_cm_per_s);
    s.max_speed_cm_s = r.Number(f, "max_speed_cm_s", "segmentation.max_speed_cm_s", s.max_speed_cm_s);
    s.new_launch_dy_cm = r.Number(f, "new_launch_dy_cm", "segmentation.new_launch_dy_cm", s.new_launch_dy_cm);
    s.min_points = r.Integer(f, "min_points", "segmentation.min_points", s.min_points);
    s.max_points = r.Integer(f, "max_points", "segmentation.max_points", s.max_points);
    s.bounce_max_z_cm = r.Number(f, "bounce_max_z_cm", "segmentation.bounce_max_z_cm", s.bounce_max_z_cm);
  }
  if (cv::FileNode f = root["labels"]; !f.empty()) {
    r.RejectUnknownKeys(f, "labels", {"points_each_side"});
    o.labels.points_each_side = r.Integer(f, "points_each_side", "labels.points_each_side", o.labels.points_each_side);
  }
  if (cv::FileNode f = root["report"]; !f.empty()) {
    r.RejectUnknownKeys(f, "report", {"plot_throws"});
    o.plot_throws = r.Integer(f, "plot_throws", "report.plot_throws", o.plot_throws);
  }
  o.spin.model = o.features.model;
  if (r.ok()) {
    for (const std::string& v : o.Validate()) {
      const size_t colon = v.find(':');
      r.Fail(v.substr(0, colon), v.substr(colon + 2));
    }
  }
  if (!r.ok()) return r.ToError();
  return o;
}

}  // namespace spinstrike
