// The tune-fuzzy report: tables and PLplot figures (spinstrike_tune).
#include <cmath>

#include "spinstrike/report.hpp"
#include "spinstrike/strike_learning.hpp"
#include "spinstrike/tune.hpp"

namespace spinstrike {
namespace {

// Membership functions of one variable, before (colour 0) and after (colour 1).
report::Plot MembershipPlot(const std::string& title, const std::string& x_label, const FuzzyVariable& before,
                            const FuzzyVariable& after) {
  report::Plot plot;
  plot.title = title;
  plot.x_label = x_label;
  plot.y_label = "membership";
  plot.y_min = 0.0;
  plot.y_max = 1.05;
  for (const auto& [var, color, label] : {std::tuple{&before, 0, "before"}, {&after, 1, "after"}}) {
    for (size_t k = 0; k < var->sets.size(); ++k) {
      const MembershipSet& s = var->sets[k];
      report::Series line;
      line.label = k == 0 ? label : "";
      line.color = color;
      line.x = {s.a, s.b, s.c, s.d};
      line.y = {s.a == s.b ? 1.0 : 0.0, 1.0, 1.0, s.c == s.d ? 1.0 : 0.0};
      plot.series.push_back(line);
    }
  }
  return plot;
}

// Control surface as a family of lines tilt(z_hp) for the five spin set centres.
report::Plot SurfacePlot(const std::string& title, SpinClass spin, const TiltController& before,
                         const TiltController& after) {
  report::Plot plot;
  plot.title = title;
  plot.x_label = "z_hp (cm)";
  plot.y_label = "tilt (deg)";
  const FuzzyVariable& z = after.params().z_hp_cm;
  const FuzzyVariable& w = after.params().For(spin).spin_per_s;
  for (int k = 0; k < kFuzzySets; ++k) {
    const double s = w.min + (w.max - w.min) * (0.1 + 0.2 * k);
    for (const auto& [ctl, tag] : {std::pair{&before, "before"}, {&after, "after"}}) {
      report::Series line;
      line.label = std::string(tag) + " s=" + report::Fixed(s, 2);
      line.color = k;
      line.style = tag[0] == 'b' ? report::Series::Style::kLinePoints : report::Series::Style::kLine;
      for (int i = 0; i <= 60; ++i) {
        const double zz = z.min + (z.max - z.min) * i / 60.0;
        line.x.push_back(zz);
        line.y.push_back(ctl->Evaluate(spin, zz, s).tilt_deg);
      }
      plot.series.push_back(line);
    }
  }
  return plot;
}

// A figure of a report and the writer of both tune-fuzzy reports: every plot as a PNG beside
// tune-fuzzy.md, which links them in order.
struct Fig {
  std::string file, alt;
  report::Plot plot;
};

Status WriteReport(const std::string& dir, const std::vector<Fig>& figs, report::Markdown& doc) {
  for (const Fig& f : figs) {
    if (Status st = report::WritePng(f.plot, JoinPath(dir, f.file)); !st) return st;
    doc.Image(f.file, f.alt);
  }
  return doc.Write(JoinPath(dir, "tune-fuzzy.md"));
}

// One class's sets before and after: its spin and tilt membership functions and its control
// surface (both tune-fuzzy reports).
void AddClassSetFigures(SpinClass c, const FuzzyParams& start, const FuzzyParams& tuned, const TiltController& before,
                        const TiltController& after, std::vector<Fig>* figs) {
  const std::string n = c == SpinClass::kTop ? "topspin" : "backspin";
  figs->push_back({"membership_" + n + "_spin.png", n + " spin sets",
                   MembershipPlot(n + " spin sets", "|a_z/v_y| (1/s)", start.For(c).spin_per_s, tuned.For(c).spin_per_s)});
  figs->push_back({"membership_" + n + "_tilt.png", n + " tilt sets",
                   MembershipPlot(n + " tilt sets", "tilt (deg)", start.For(c).tilt_deg, tuned.For(c).tilt_deg)});
  figs->push_back({"surface_" + n + ".png", n + " control surface",
                   SurfacePlot(n + " control surface (points: before, lines: after)", c, before, after)});
}

}  // namespace

Status WriteTuneReport(const std::string& dir, const TuneSummary& sum, const std::vector<TuningSample>& samples,
                       const std::string& command) {
  if (Status st = EnsureDirectory(dir); !st) return st;
  auto before = TiltController::Create(sum.start);
  auto after = TiltController::Create(sum.tuned);
  if (!before) return before.error();
  if (!after) return after.error();
  report::Markdown doc;
  doc.Heading(1, "Fuzzy tilt tuning");
  doc.Paragraph("Command: `" + command + "`");
  doc.Paragraph(sum.BriefReport() + ".");
  doc.Paragraph(
      "Ideal tilt: the middle of the throw's success window of tilt (ideal_tilt.aim window_centre; or the "
      "tilt whose return lands on strike.yml's target, aim landing_target), struck with the true contact "
      "point and time. "
      "Success: the held-out throws struck with the true contact point and time at the controller's tilt "
      "(prediction errors excluded, so this isolates the racket angle).");
  doc.Paragraph(sum.FullReport());

  std::vector<Fig> figs;
  figs.push_back({"membership_z_hp.png", "z_hp sets",
                  MembershipPlot("z_hp sets (shared)", "z_hp (cm)", sum.start.z_hp_cm, sum.tuned.z_hp_cm)});
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    const std::string n = c == SpinClass::kTop ? "topspin" : "backspin";
    AddClassSetFigures(c, sum.start, sum.tuned, *before, *after, &figs);
    const auto& eb = c == SpinClass::kTop ? sum.err_before_top : sum.err_before_back;
    const auto& ea = c == SpinClass::kTop ? sum.err_after_top : sum.err_after_back;
    if (!eb.empty()) {
      double lo = 0.0, hi = 0.0;
      for (double e : eb) lo = std::min(lo, e), hi = std::max(hi, e);
      for (double e : ea) lo = std::min(lo, e), hi = std::max(hi, e);
      report::Plot h;
      h.title = n + ": held-out tilt error (controller - ideal)";
      h.x_label = "tilt error (deg)";
      h.y_label = "throws";
      h.series = {report::Histogram("before", eb, 20, lo - 0.5, hi + 0.5),
                  report::Histogram("after", ea, 20, lo - 0.5, hi + 0.5)};
      figs.push_back({"tilt_error_" + n + ".png", n + " tilt errors", h});
    }
    report::Plot ideal;
    ideal.title = n + ": ideal tilt vs controller input z_hp";
    ideal.x_label = "z_hp (cm)";
    ideal.y_label = "tilt (deg)";
    report::Series pts, ctl_after;
    pts.label = "ideal";
    pts.style = report::Series::Style::kPoints;
    ctl_after.label = "tuned controller";
    ctl_after.style = report::Series::Style::kPoints;
    for (const auto& s : samples) {
      if (s.spin != c) continue;
      pts.x.push_back(s.z_hp_cm);
      pts.y.push_back(s.ideal_tilt_deg);
      ctl_after.x.push_back(s.z_hp_cm);
      ctl_after.y.push_back(after->Evaluate(c, s.z_hp_cm, s.spin_per_s).tilt_deg);
    }
    if (!pts.x.empty()) {
      ideal.series = {pts, ctl_after};
      figs.push_back({"ideal_" + n + ".png", n + " ideal tilts", ideal});
    }
  }
  return WriteReport(dir, figs, doc);
}

Status WriteStrikeLearningReport(const std::string& dir, const StrikeLearningSummary& sum,
                                 const std::vector<StrikeOutcome>& strikes, const std::string& command) {
  if (Status st = EnsureDirectory(dir); !st) return st;
  auto before = TiltController::Create(sum.start);
  auto after = TiltController::Create(sum.tuned);
  if (!before) return before.error();
  if (!after) return after.error();
  report::Markdown doc;
  doc.Heading(1, "Fuzzy tilt tuning from strike outcomes");
  doc.Paragraph("Command: `" + command + "`");
  doc.Paragraph(sum.BriefReport() + ".");
  doc.Paragraph(
      "No truth: per spin class, an ordered-logit model of the verdicts (net = face too closed, long = too open, ok "
      "inside) against the tilt used, given the controller's inputs; its window centre is fitted to the sets "
      "(docs/strike-learning.md). Expected success: the model's probability of a return at the logged inputs. The "
      "next round's practice offsets are in the practice plan (practice.yml).");
  doc.Paragraph(sum.FullReport());
  std::vector<Fig> figs;
  figs.push_back({"membership_z_hp.png", "z_hp sets",
                  MembershipPlot("z_hp sets (shared)", "z_hp (cm)", sum.start.z_hp_cm, sum.tuned.z_hp_cm)});
  for (SpinClass c : {SpinClass::kTop, SpinClass::kBack}) {
    const ClassLearning& L = c == SpinClass::kTop ? sum.top : sum.back;
    if (!L.learned) continue;
    const std::string n = c == SpinClass::kTop ? "topspin" : "backspin";
    report::Plot v;
    v.title = n + ": verdicts against the learned window (tilt - centre)";
    v.x_label = "z_hp (cm)";
    v.y_label = "tilt - learned centre (deg)";
    report::Series ok, net, lng, tuned, lo, hi;
    ok.label = "ok";
    net.label = "net";
    lng.label = "long";
    tuned.label = "tuned sets";
    for (report::Series* p : {&ok, &net, &lng, &tuned}) p->style = report::Series::Style::kPoints;
    ok.color = 2, net.color = 0, lng.color = 1, tuned.color = 4;
    double z_lo = 1e300, z_hi = -1e300;
    for (const StrikeOutcome& s : strikes) {
      if (s.spin != c) continue;
      const double mu = L.model.Centre(s.z_hp_cm, s.spin_per_s);
      report::Series* to = s.reason == StrikeReason::kOk ? &ok : s.reason == StrikeReason::kNet ? &net
                           : s.reason == StrikeReason::kLong ? &lng : nullptr;
      if (to != nullptr) {
        to->x.push_back(s.z_hp_cm);
        to->y.push_back(s.tilt_deg - mu);
      }
      tuned.x.push_back(s.z_hp_cm);
      tuned.y.push_back(after->Evaluate(c, s.z_hp_cm, s.spin_per_s).tilt_deg - mu);
      z_lo = std::min(z_lo, s.z_hp_cm);
      z_hi = std::max(z_hi, s.z_hp_cm);
    }
    lo.label = "window edges +-h";
    lo.color = hi.color = 3;
    lo.x = hi.x = {z_lo, z_hi};
    lo.y = {-L.model.half_width_deg, -L.model.half_width_deg};
    hi.y = {L.model.half_width_deg, L.model.half_width_deg};
    for (report::Series* p : {&tuned, &ok, &net, &lng, &lo, &hi})  // the verdicts drawn over the sets
      if (!p->x.empty()) v.series.push_back(*p);
    // Headroom above the points for the legend.
    double y_lo = -L.model.half_width_deg, y_hi = L.model.half_width_deg;
    for (const report::Series& p : v.series)
      for (double y : p.y)
        if (std::isfinite(y)) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    v.y_min = y_lo - 0.05 * (y_hi - y_lo);
    v.y_max = y_hi + 0.5 * (y_hi - y_lo);
    figs.push_back({"verdicts_" + n + ".png", n + " verdicts", v});
    AddClassSetFigures(c, sum.start, sum.tuned, *before, *after, &figs);
  }
  return WriteReport(dir, figs, doc);
}

}  // namespace spinstrike
