// strike.yml (spinstrike_params).
#include <opencv2/core.hpp>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

cv::FileNode Section(NodeReader& rd, const cv::FileNode& root, const std::string& key,
                     const std::vector<std::string>& known) {
  const cv::FileNode n = root[key];
  if (n.empty() || n.isNone()) return {};  // optional: defaults stay
  if (!n.isMap()) {
    rd.Fail(key, "expected a map");
    return {};
  }
  rd.RejectUnknownKeys(n, key, known);
  return n;
}

// [top, back] pair.
void Pair(NodeReader& rd, const cv::FileNode& n, const std::string& key, const std::string& path, double& top,
          double& back) {
  const auto v = rd.Numbers(n, key, path, {top, back});
  if (v.size() != 2) {
    rd.Fail(path, "expected [topspin, backspin]");
    return;
  }
  top = v[0];
  back = v[1];
}

}  // namespace

Result<StrikeParams> LoadStrikeParams(const std::string& path) {
  auto file = OpenParamFile(path, kStrikeFormat, {kStrikeVersion});
  if (!file) return file.error();
  const cv::FileNode root = file->fs.root();
  NodeReader rd(path);
  rd.RejectUnknownKeys(root, "",
                       {"format", "version", "description", "provenance", "racket", "contact", "return",
                        "ideal_tilt", "prediction_errors"});
  StrikeParams c;
  StrikeModel& m = c.model;
  if (const cv::FileNode n = Section(rd, root, "racket", {"radius_cm", "restitution", "friction"}); !n.empty()) {
    m.racket_radius_cm = rd.Number(n, "radius_cm", "racket.radius_cm", m.racket_radius_cm);
    m.racket.restitution = rd.Number(n, "restitution", "racket.restitution", m.racket.restitution);
    m.racket.friction = rd.Number(n, "friction", "racket.friction", m.racket.friction);
  }
  if (const cv::FileNode n = Section(rd, root, "contact", {"scan_step_ms"}); !n.empty())
    m.contact_scan_ms = rd.Number(n, "scan_step_ms", "contact.scan_step_ms", m.contact_scan_ms);
  if (const cv::FileNode n = Section(rd, root, "return", {"max_ms", "step_ms"}); !n.empty()) {
    m.return_max_ms = rd.Number(n, "max_ms", "return.max_ms", m.return_max_ms);
    m.return_step_ms = rd.Number(n, "step_ms", "return.step_ms", m.return_step_ms);
  }
  if (const cv::FileNode n = Section(rd, root, "ideal_tilt", {"aim", "window_step_deg", "target_cm", "scan_step_deg"});
      !n.empty()) {
    const std::string aim = rd.Text(n, "aim", "ideal_tilt.aim", ToString(c.ideal.aim));
    if (!IdealAimFromString(aim, &c.ideal.aim))
      rd.Fail("ideal_tilt.aim", "expected window_centre or landing_target, got '" + aim + "'");
    c.ideal.window_step_deg =
        rd.Number(n, "window_step_deg", "ideal_tilt.window_step_deg", c.ideal.window_step_deg);
    const auto t = rd.Numbers(n, "target_cm", "ideal_tilt.target_cm", {c.ideal.target_x_cm, c.ideal.target_y_cm});
    if (t.size() != 2) {
      rd.Fail("ideal_tilt.target_cm", "expected [x, y]");
    } else {
      c.ideal.target_x_cm = t[0];
      c.ideal.target_y_cm = t[1];
    }
    c.ideal.scan_step_deg = rd.Number(n, "scan_step_deg", "ideal_tilt.scan_step_deg", c.ideal.scan_step_deg);
  }
  if (const cv::FileNode n = Section(rd, root, "prediction_errors",
                                     {"x_sd_cm", "z_sd_cm", "t_sd_ms", "spin_sd_per_s", "misclassify_prob"});
      !n.empty()) {
    PredictionErrors& e = c.errors;
    Pair(rd, n, "x_sd_cm", "prediction_errors.x_sd_cm", e.x_sd_cm_top, e.x_sd_cm_back);
    Pair(rd, n, "z_sd_cm", "prediction_errors.z_sd_cm", e.z_sd_cm_top, e.z_sd_cm_back);
    Pair(rd, n, "t_sd_ms", "prediction_errors.t_sd_ms", e.t_sd_ms_top, e.t_sd_ms_back);
    e.spin_sd_per_s = rd.Number(n, "spin_sd_per_s", "prediction_errors.spin_sd_per_s", e.spin_sd_per_s);
    e.misclassify_prob = rd.Number(n, "misclassify_prob", "prediction_errors.misclassify_prob", e.misclassify_prob);
  }
  if (!rd.ok()) return rd.ToError();
  std::vector<std::string> problems = m.Validate();
  const PredictionErrors& e = c.errors;
  for (const auto& [v, key] : {std::pair{e.x_sd_cm_top, "prediction_errors.x_sd_cm"}, {e.x_sd_cm_back, "prediction_errors.x_sd_cm"},
                               {e.z_sd_cm_top, "prediction_errors.z_sd_cm"}, {e.z_sd_cm_back, "prediction_errors.z_sd_cm"},
                               {e.t_sd_ms_top, "prediction_errors.t_sd_ms"}, {e.t_sd_ms_back, "prediction_errors.t_sd_ms"},
                               {e.spin_sd_per_s, "prediction_errors.spin_sd_per_s"}})
    if (v < 0.0) problems.push_back(std::string(key) + ": a standard deviation cannot be negative");
  if (!(e.misclassify_prob >= 0.0 && e.misclassify_prob <= 1.0))
    problems.push_back("prediction_errors.misclassify_prob: expected a probability in [0, 1]");
  if (!(c.ideal.scan_step_deg > 0.0)) problems.push_back("ideal_tilt.scan_step_deg: expected > 0");
  if (!(c.ideal.window_step_deg > 0.0 && c.ideal.window_step_deg <= 5.0))
    problems.push_back("ideal_tilt.window_step_deg: expected 0 < step <= 5 deg (windows are a few deg wide)");
  for (const auto& p : problems) rd.Fail(p.substr(0, p.find(": ")), p.substr(p.find(": ") + 2));
  if (!rd.ok()) return rd.ToError();
  return c;
}

}  // namespace spinstrike
