#include <cmath>
#include <sstream>

#include "spinstrike/dataset.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike {

Status WriteExtractionReport(const std::string& dir, const ExtractionResult& result, const ExtractionOptions& o,
                             const std::string& input) {
  if (Status st = EnsureDirectory(dir); !st) return st;
  const ExtractionSummary& s = result.summary;
  const Dataset& ds = result.dataset;
  report::Markdown md;
  md.Heading(1, "Dataset extraction");
  md.Paragraph("Input: `" + input + "`. Hitting plane y = " + report::Fixed(o.labels.y_hp_cm, 1) +
               " cm; features at point " + std::to_string(o.features.point) + " from a " +
               ToString(o.features.method) + " fit over " + std::to_string(o.features.window) +
               " points; k_D = " + report::Fixed(o.features.model.k_drag_per_m, 4) +
               " 1/m; spin threshold " + report::Fixed(o.spin.threshold_sigmas, 1) + " sigma and " +
               report::Fixed(o.spin.min_abs_cm_s2, 0) + " cm/s^2. Rules: docs/dataset.md.");
  md.Paragraph(s.BriefReport());

  md.Heading(2, "Counts");
  std::vector<std::vector<std::string>> rows = {
      {"frames", std::to_string(s.source.frames)},
      {"frames with a 3-D measurement", std::to_string(s.source.measured)},
      {"left / right camera without detection", std::to_string(s.source.missing_left) + " / " +
                                                     std::to_string(s.source.missing_right)},
      {"stereo pairs rejected (epipolar)", std::to_string(s.source.epipolar_rejected)},
      {"stereo pairs rejected (behind a camera)", std::to_string(s.source.behind_camera)},
      {"points rejected by the gating (false detections)", std::to_string(s.outliers)},
      {"fragments (tracks shorter than " + std::to_string(o.segmentation.min_points) + " points)",
       std::to_string(s.fragments)},
      {"throws found", std::to_string(s.found)},
      {"throws kept", std::to_string(s.kept)}};
  for (const auto& [reason, n] : s.dropped) rows.push_back({"dropped: " + reason, std::to_string(n)});
  md.Table({"what", "count"}, rows);

  md.Heading(2, "Spin classes");
  std::vector<std::vector<std::string>> spin_rows;
  for (const char* spin : {"top", "back", "none"}) {
    std::vector<double> az, score;
    for (const auto& r : ds.rows)
      if (r.spin == spin) {
        az.push_back(r.az11);
        score.push_back(ds.Extra(r, "spin_score"));
      }
    double mean_az = 0, mean_score = 0;
    for (double v : az) mean_az += v / static_cast<double>(az.size());
    for (double v : score) mean_score += v / static_cast<double>(score.size());
    spin_rows.push_back({spin, std::to_string(az.size()), az.empty() ? "—" : report::Fixed(mean_az, 0),
                         score.empty() ? "—" : report::Fixed(mean_score, 1)});
  }
  md.Table({"class", "throws", "mean az11 cm/s^2", "mean spin score (az/sd)"}, spin_rows);

  // Fig. 2: measured flights and the drag-only model.
  if (!s.plots.empty()) {
    report::Plot fig;
    fig.title = "Measured flights and the drag-only model (paper's Fig. 2)";
    fig.x_label = "y (cm)";
    fig.y_label = "z (cm)";
    int color = 0;
    for (const ThrowPlot& p : s.plots) {
      report::Series meas;
      meas.label = "throw " + std::to_string(p.throw_id) + " (" + p.spin + ")";
      meas.x = p.y_cm;
      meas.y = p.z_cm;
      meas.style = report::Series::Style::kPoints;
      meas.color = color % 8;
      report::Series model;
      model.label = color == 0 ? "drag-only model" : "";
      model.x = p.model_y_cm;
      model.y = p.model_z_cm;
      model.color = color % 8;
      fig.series.push_back(meas);
      fig.series.push_back(model);
      ++color;
    }
    fig.x_min = std::max(o.labels.y_hp_cm - 20, -100.0);
    if (Status st = report::WritePng(fig, JoinPath(dir, "flights_vs_drag_model.png")); !st) return st;
    md.Heading(2, "Flights against the drag-only model");
    md.Paragraph("Points: measured positions. Lines: the drag-only model (Eq. 1-2) from the spin fit's state at "
                 "point 1, over the pre-bounce points. Topspin falls below it, backspin stays above.");
    md.Image("flights_vs_drag_model.png", "flights and drag-only model");
  }

  md.Heading(2, "Feature histograms");
  struct Hist {
    const char* name;
    const char* unit;
    double DatasetRow::*field;
  };
  const Hist hists[] = {{"az11", "cm/s^2", &DatasetRow::az11},   {"az_vy11", "1/s", &DatasetRow::az_vy11},
                        {"vy11", "cm/s", &DatasetRow::vy11},     {"vz11", "cm/s", &DatasetRow::vz11},
                        {"z11", "cm", &DatasetRow::z11},         {"x_hit", "cm", &DatasetRow::x_hit},
                        {"z_hit", "cm", &DatasetRow::z_hit},     {"t_hit_ms", "ms", &DatasetRow::t_hit_ms}};
  for (const Hist& h : hists) {
    report::Plot plot;
    plot.title = std::string(h.name) + " by spin class";
    plot.x_label = std::string(h.name) + " (" + h.unit + ")";
    plot.y_label = "throws";
    double lo = 1e300, hi = -1e300;
    for (const auto& r : ds.rows) {
      lo = std::min(lo, r.*h.field);
      hi = std::max(hi, r.*h.field);
    }
    if (!(hi > lo)) hi = lo + 1;
    int color = 1;
    for (const char* spin : {"top", "back", "none"}) {
      std::vector<double> v;
      for (const auto& r : ds.rows)
        if (r.spin == spin) v.push_back(r.*h.field);
      if (!v.empty()) {
        report::Series series = report::Histogram(spin, v, 30, lo, hi);
        series.color = color;
        plot.series.push_back(series);
      }
      ++color;
    }
    const std::string file = std::string("hist_") + h.name + ".png";
    if (Status st = report::WritePng(plot, JoinPath(dir, file)); !st) return st;
    md.Image(file, h.name);
  }
  return md.Write(JoinPath(dir, "extraction.md"));
}

}  // namespace spinstrike
