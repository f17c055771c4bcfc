// Markdown reports with PLplot figures for fit-regressors and fit-physics.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "spinstrike/fit.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike {
namespace {

using report::Fixed;

std::string Cell(const ErrorStats& s, int decimals) { return report::MaeSd(s.mae, s.sd, s.n, decimals); }


}  // namespace

Status WriteFitReport(const std::string& dir, const RegressorsFile& f, const Dataset& ds) {
  if (Status s = EnsureDirectory(dir); !s) return s;
  report::Markdown md;
  md.Heading(1, "fit-regressors");
  md.Paragraph("Dataset `" + f.dataset + "` (fnv1a64 " + f.dataset_hash + ", " + std::to_string(ds.rows.size()) +
               " throws). Split: test fraction " + Fixed(f.test_fraction, 2) + ", seed " + std::to_string(f.seed) +
               ", " + std::to_string(f.folds) + "-fold CV on the training set, " + (f.robust ? "Huber" : "least-squares") +
               " fits. Physics constants: " + f.physics_source + ". Physics estimator noise: position_sd_cm " +
               Fixed(f.regs.estimator.position_sd_cm, 3) + " (" + (f.estimator_source.empty() ? "given" : f.estimator_source) +
               "). Errors: mean |error| ± sd of the signed error (n).");
  std::vector<std::vector<std::string>> rows;
  for (const auto& [k, v] : f.counts) rows.push_back({k, std::to_string(v)});
  md.Table({"count", "throws"}, rows);
  for (int c = 0; c < kSpinClassCount; ++c) {
    if (!f.regs.has_class[static_cast<size_t>(c)]) continue;
    const std::string cls = ToString(static_cast<SpinClass>(c));
    md.Heading(2, "spin " + cls);
    const ClassModels& m = f.regs.models[static_cast<size_t>(c)];
    const std::pair<const char*, const LinearModel*> models[] = {{"paper.z_hp", &m.paper_z_hp}, {"paper.t_h", &m.paper_t_h},
                                                                 {"hybrid.z_hp", &m.hybrid_z_hp}, {"hybrid.t_h", &m.hybrid_t_h},
                                                                 {"hybrid.x_hp", &m.hybrid_x_hp}};
    std::vector<std::vector<std::string>> score_rows;
    for (const auto& [name, model] : models) {
      if (model->empty()) continue;
      std::string eq = Fixed(model->coef[0], 4);
      for (size_t i = 0; i < model->features.size(); ++i) {
        const double w = model->coef[i + 1];
        eq += (w < 0 ? " − " : " + ") + Fixed(std::abs(w), 5) + " " + ToString(model->features[i]);
        if (!model->se.empty()) eq += " (±" + Fixed(model->se[i + 1], 5) + ")";
      }
      md.Paragraph("`" + std::string(name) + "` = " + eq);
      auto it = f.scores.find(cls + "." + name);
      if (it != f.scores.end())
        score_rows.push_back({name, Cell(it->second.train, 2), Cell(it->second.test, 2),
                              it->second.folds ? Fixed(it->second.cv_mae, 2) + " ± " + Fixed(it->second.cv_sd, 2) : "—"});
    }
    md.Table({"model", "train", "test", "CV mae ± sd over folds"}, score_rows);
  }
  md.Heading(2, "The table bounce the refinement uses");
  md.Paragraph(
      "Bounce: " + (f.bounce_source.empty() ? std::string("nakashima") : f.bounce_source) +
      ". Each bounce is measured in a throw's points (drag + Magnus fits of the points on either side, met at the "
      "contact); the correction of Nakashima's outgoing velocity is a ridge regression on the incoming velocity "
      "and spin per half of the table (docs/predict.md). rms |v after − measured| in cm/s: with Nakashima alone "
      "and with the correction (training bounces: leave-one-out). Contact gap: median height of the "
      "post-bounce flight's ball bottom at the moment the pre-bounce flight meets the table (a table plane "
      "that is not at z = 0, or a bounce the flight model does not follow).");
  std::vector<std::vector<std::string>> bounce_rows;
  for (int h = 0; h < kTableHalfCount; ++h) {
    const BounceScores& b = f.bounce_scores[static_cast<size_t>(h)];
    const bool active = f.regs.learned_bounce[static_cast<size_t>(h)].active;
    auto cell = [](double v) { return std::isfinite(v) ? Fixed(v, 1) : std::string("—"); };
    bounce_rows.push_back({ToString(static_cast<TableHalf>(h)), active ? "learned" : "nakashima",
                           std::to_string(b.train_n) + " / " + std::to_string(b.test_n),
                           cell(b.train_nakashima_cm_s) + " / " + cell(b.train_learned_cm_s),
                           cell(b.test_nakashima_cm_s) + " / " + cell(b.test_learned_cm_s),
                           std::isfinite(b.contact_gap_cm) ? Fixed(b.contact_gap_cm, 2) : "—"});
  }
  md.Table({"half", "used", "bounces train / test", "train nakashima / learned", "test nakashima / learned",
            "contact gap cm"},
           bounce_rows);
  md.Heading(2, "The spin prior of the physics fit");
  md.Paragraph("Spin prior: " + (f.spin_prior_source.empty() ? std::string("the estimator's") : f.spin_prior_source) +
               ". The point-11 fit (and the refinement's pre-bounce fits) is done twice: the velocity of the first "
               "fit sets the prior's mean kw = coef [1, v], its sd the regression's residual sd per axis "
               "(docs/predict.md).");
  return md.Write(JoinPath(dir, "fit-regressors.md"));
}

Status WritePhysicsReport(const std::string& dir, const PhysicsFitSummary& s) {
  if (Status st = EnsureDirectory(dir); !st) return st;
  report::Markdown md;
  md.Heading(1, "fit-physics");
  md.Paragraph(s.BriefReport());
  const PhysicsFile& r = s.result;
  md.Table({"constant", "fitted", "sd", "PHYSICS.md range"},
           {{"k_D (1/m)", Fixed(r.physics.ball.k_drag_per_m, 4), Fixed(r.k_drag_sd, 4), "0.13-0.16"},
            {"k_M (1/rad)", Fixed(r.physics.ball.k_magnus_per_rad, 5), Fixed(r.k_magnus_sd, 5), "0.0017-0.003"},
            {"e", Fixed(r.physics.table.restitution, 3), Fixed(r.restitution_sd, 3), "0.88-0.95"},
            {"mu", Fixed(r.physics.table.friction, 3), Fixed(r.friction_sd, 3), "0.20-0.25"}});
  if (!s.spreads.empty()) {
    md.Heading(2, "Ball-to-ball variation");
    md.Paragraph(
        "Each flight refitted with its own constants (held loosely at the population's: the prior keeps what a "
        "flight does not show). Over the flights that determine a constant (k_M, e and mu: flights with their "
        "bounce in the fit): the median, the robust sd (1.4826 x MAD) of the per-flight values, their median "
        "standard error, and the spread left when that error is taken out, sqrt(max(0, sd^2 - se^2)): the "
        "variation of the balls and the launcher, the measurement removed. A spread of 0 means the flights "
        "cannot tell it from their own error. Per flight: spins.csv.");
    std::vector<std::vector<std::string>> rows;
    for (const ConstantSpread& c : s.spreads) {
      const int d = c.name == "k_M" ? 5 : (c.name == "k_D" ? 4 : 3);
      rows.push_back({c.name, std::to_string(c.flights), Fixed(c.median, d), Fixed(c.robust_sd, d),
                      Fixed(c.median_se, d), Fixed(c.spread, d)});
    }
    md.Table({"constant", "flights", "median", "robust sd", "median se", "spread"}, rows);
  }
  if (!s.spins.empty()) {
    md.Heading(2, "Spin axes per flight class");
    md.Paragraph(
        "Each flight's fitted spin w (rad/s) relative to the nominal axis e_z x heading (topspin; opposite for "
        "backspin): side = tilt toward +Z (sidespin, from the lateral curve), gyro = turn about +Z "
        "(spin along the flight; only the bounce's sideways kick measures it, so over flights with the bounce "
        "in the fit). The sd includes the per-flight estimation error: an upper bound of the launcher's spread (--axis-noise measures it). "
        "Per flight: spins.csv.");
    std::vector<std::vector<std::string>> rows;
    for (const auto& st : SpinAxisStatistics(s.spins))
      rows.push_back({st.spin.empty() ? "—" : st.spin, std::to_string(st.flights), std::to_string(st.bounce_flights),
                      Fixed(st.w_mean, 0) + " ± " + Fixed(st.w_sd, 0), Fixed(st.side_mean, 2), Fixed(st.side_sd, 2),
                      Fixed(st.gyro_mean, 2), Fixed(st.gyro_sd, 2)});
    md.Table({"spin", "flights", "with bounce", "|w| rad/s", "side mean deg", "side sd deg", "gyro mean deg",
              "gyro sd deg"},
             rows);
    if (!s.axis_noise.empty()) {
      md.Paragraph(
          "Estimation noise (parametric bootstrap, `--axis-noise`): each top/back flight rebuilt with its fitted "
          "state and its spin on the nominal axis, at its own sample times, with Gaussian noise of its own "
          "residual sd per axis (1.4826 x MAD), refitted with the constants held; the tilts found are pure "
          "estimation error. Spread = sqrt(max(0, sd^2 - rms^2)): the launcher's own, the measurement removed.");
      std::vector<std::vector<std::string>> nrows;
      for (const auto& n : s.axis_noise)
        nrows.push_back({n.spin, std::to_string(n.flights), std::to_string(n.bounce_flights),
                         std::to_string(n.replicates), Fixed(n.side_rms_deg, 2), Fixed(n.side_spread_deg, 2),
                         Fixed(n.gyro_rms_deg, 2), Fixed(n.gyro_spread_deg, 2)});
      md.Table({"spin", "flights", "with bounce", "draws", "side noise rms deg", "side spread deg",
                "gyro noise rms deg", "gyro spread deg"},
               nrows);
    }
    std::ofstream csv(JoinPath(dir, "spins.csv"));
    csv << "flight,spin,bounce_used,points,wx_rad_s,wy_rad_s,wz_rad_s,w_rad_s,vx0_mps,vy0_mps,vz0_mps,side_deg,gyro_deg,"
           "res_sd_x_cm,res_sd_y_cm,res_sd_z_cm,points_after_bounce,k_drag_per_m,k_magnus_per_rad,restitution,friction,"
           "k_drag_sd,k_magnus_sd,restitution_sd,friction_sd\n";
    for (const auto& f : s.spins) {
      csv << f.id << "," << f.spin << "," << (f.bounce_used ? 1 : 0) << "," << f.points << "," << Fixed(f.w_radps.x(), 2)
          << "," << Fixed(f.w_radps.y(), 2) << "," << Fixed(f.w_radps.z(), 2) << "," << Fixed(f.w_radps.norm(), 2) << ","
          << Fixed(f.v0_mps.x(), 4) << "," << Fixed(f.v0_mps.y(), 4) << "," << Fixed(f.v0_mps.z(), 4) << ","
          << Fixed(f.side_deg, 3) << "," << Fixed(f.gyro_deg, 3) << "," << Fixed(f.residual_sd_cm.x(), 3) << ","
          << Fixed(f.residual_sd_cm.y(), 3) << "," << Fixed(f.residual_sd_cm.z(), 3) << "," << f.points_after_bounce;
    for (int k = 0; k < 4; ++k) csv << "," << (f.constants.ok ? Fixed(f.constants.value[k], 6) : "nan");
    for (int k = 0; k < 4; ++k) csv << "," << (f.constants.ok ? Fixed(f.constants.sd[k], 6) : "nan");
    csv << "\n";
    }
    if (!csv) return Error{JoinPath(dir, "spins.csv") + ": cannot write"};
  }
  md.Bullets(s.notes);
  return md.Write(JoinPath(dir, "fit-physics.md"));
}

}  // namespace spinstrike
