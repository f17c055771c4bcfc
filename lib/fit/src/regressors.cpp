// fit-regressors: the paper's Eq. 7/8 per spin class and the hybrid models, with a seeded
// train/test split, k-fold CV and error scores.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "spinstrike/fit.hpp"

namespace spinstrike {
namespace {

const std::vector<Feature>& HybridZtFeatures() {
  static const std::vector<Feature> f = {Feature::kZPhys, Feature::kTPhys, Feature::kKwx,   Feature::kZ11,
                                         Feature::kVz11,  Feature::kVy11,  Feature::kAzVy11};
  return f;
}
const std::vector<Feature>& HybridXFeatures() {
  static const std::vector<Feature> f = {Feature::kXPhys, Feature::kXEq6, Feature::kKwz, Feature::kKwy};
  return f;
}

struct Sample {
  FeatureVector x;
  double target[3];  // z_hit, t_hit_ms, x_hit
};

bool Usable(const Sample& s, const std::vector<Feature>& features) {
  for (Feature f : features)
    if (!std::isfinite(s.x[static_cast<size_t>(f)])) return false;
  return true;
}

Result<LinearFitSummary> FitOn(const std::vector<const Sample*>& rows, const std::vector<Feature>& features, int target,
                               const LinearFitOptions& lo) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(features.size()));
  Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size()));
  std::vector<std::string> names;
  for (Feature f : features) names.push_back(ToString(f));
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t j = 0; j < features.size(); ++j)
      X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i]->x[static_cast<size_t>(features[j])];
    y[static_cast<Eigen::Index>(i)] = rows[i]->target[target];
  }
  return FitLinear(X, y, names, lo);
}

LinearModel ToModel(const std::vector<Feature>& features, const LinearFitSummary& s) {
  LinearModel m;
  m.features = features;
  m.coef = s.coef;
  m.se = s.se;
  return m;
}

std::vector<double> Errors(const LinearModel& m, const std::vector<const Sample*>& rows, int target) {
  std::vector<double> e;
  for (const Sample* s : rows) e.push_back(m.Evaluate(s->x) - s->target[target]);
  return e;
}

}  // namespace

Violations RegressorFitOptions::Validate() const {
  Violations v;
  if (!(test_fraction >= 0.0 && test_fraction < 0.9)) v.push_back("test fraction must be in [0, 0.9)");
  if (folds != 0 && (folds < 2 || folds > 50)) v.push_back("folds must be 0 (no CV) or 2..50");
  if (min_class_throws < 8) v.push_back("min throws per class must be >= 8");
  if (min_bounces < 8) v.push_back("min bounces per table half must be >= 8");
  if (!(huber_z_cm > 0 && huber_t_ms > 0 && huber_x_cm > 0)) v.push_back("Huber scales must be > 0");
  Append(&v, "estimator.", estimator.Validate());
  Append(&v, "refine.", refine.Validate());
  for (Feature f : paper_features)
    if (IsPhysicsFeature(f)) v.push_back(std::string("feature '") + ToString(f) + "' is not a dataset column");
  return v;
}

Result<RegressorsFile> FitRegressors(const Dataset& ds, const ThrowPoints* points, const RegressorFitOptions& o) {
  if (Violations v = o.Validate(); !v.empty()) return ViolationError("options", v);
  if (o.hybrid && points == nullptr) return Error{ds.path + ": the hybrid fit needs the throw-points file"};
  RegressorsFile file;
  Regressors& regs = file.regs;
  regs.y_hp_cm = o.y_hp_cm;
  regs.physics = o.physics;
  regs.estimator = o.estimator;
  file.estimator_source = "given";
  if (o.position_sd_from_data) {
    std::vector<double> rms;
    for (const DatasetRow& row : ds.rows)
      if (const double v = ds.Extra(row, "fit_rms_cm"); std::isfinite(v) && v > 0) rms.push_back(v);
    if (rms.size() >= 5) {
      auto mid = rms.begin() + static_cast<long>(rms.size() / 2);
      std::nth_element(rms.begin(), mid, rms.end());
      regs.estimator.position_sd_cm = std::clamp(*mid / std::sqrt(3.0), 0.05, 10.0);
      std::ostringstream ss;
      ss.precision(3);
      ss << "measured: median fit_rms_cm " << *mid << " cm over " << rms.size() << " throws / sqrt(3)";
      file.estimator_source = ss.str();
    } else {
      file.estimator_source = "given (the dataset has no fit_rms_cm column to measure it from)";
    }
  }
  regs.refine = o.refine;
  regs.none_uses = SpinClass::kTop;
  file.physics_source = o.physics_source;
  file.dataset = ds.path;
  file.dataset_hash = HashFile(ds.path);
  file.test_fraction = o.test_fraction;
  file.seed = o.seed;
  file.folds = o.folds;
  file.robust = o.robust;
  const std::vector<Feature>& paper_features = o.paper_features.empty() ? PaperFeatures() : o.paper_features;

  // Each class's throws and their split (seeded per class).
  std::array<std::vector<int>, kSpinClassCount> ids;
  for (const DatasetRow& row : ds.rows) {
    SpinClass spin = SpinClass::kNone;
    SpinClassFromString(row.spin, &spin);  // ReadDataset accepts only top, back and none
    ids[static_cast<size_t>(spin)].push_back(row.throw_id);
  }
  std::array<Split, kSpinClassCount> splits;
  for (int c = 0; c < kSpinClassCount; ++c)
    splits[static_cast<size_t>(c)] =
        SplitIds(ids[static_cast<size_t>(c)], o.test_fraction, o.seed * 1000003ULL + static_cast<std::uint64_t>(c));
  auto fitted = [&](int c) { return static_cast<int>(ids[static_cast<size_t>(c)].size()) >= o.min_class_throws; };

  // The rig's table bounce (used by the refinement), from the training throws of the fitted
  // classes.
  file.bounce_source = "nakashima (the physics constants' e and mu)";
  file.spin_prior_source = "the estimator's (kw_prior_sd_per_s around zero)";
  std::vector<MeasuredBounce> train_b, test_b;
  if (o.hybrid && (o.learn_bounce || o.learn_spin_prior)) {
    for (int c = 0; c < kSpinClassCount; ++c) {
      if (!fitted(c)) continue;
      for (int pass = 0; pass < 2; ++pass)
        for (int id : pass == 0 ? splits[static_cast<size_t>(c)].train : splits[static_cast<size_t>(c)].test) {
          auto it = points->find(id);
          if (it == points->end()) continue;  // reported below
          const std::vector<MeasuredBounce> m = MeasureBounces(regs.physics, regs.estimator, id, it->second);
          (pass == 0 ? train_b : test_b).insert((pass == 0 ? train_b : test_b).end(), m.begin(), m.end());
        }
    }
  }
  if (o.hybrid && o.learn_bounce) {
    file.bounce_scores = FitBounceCorrections(regs.physics, train_b, test_b, o.min_bounces, &regs.learned_bounce);
    std::ostringstream ss;
    ss << "learned from the training throws' bounces";
    for (int h = 0; h < kTableHalfCount; ++h) {
      const BounceCorrection& b = regs.learned_bounce[static_cast<size_t>(h)];
      ss << (h ? ", " : ": ") << ToString(static_cast<TableHalf>(h)) << " half "
         << (b.active ? std::to_string(b.bounces) + " bounces"
                      : "nakashima (" + std::to_string(file.bounce_scores[static_cast<size_t>(h)].train_n) +
                            " bounces, fewer than " + std::to_string(o.min_bounces) + " or no gain)");
    }
    file.bounce_source = ss.str();
  }
  if (o.hybrid && o.learn_spin_prior) {
    // Each training throw's spin as its whole flight to the first bounce shows it, against the
    // velocity its feature-point fit finds; throws whose first bounce is on the robot's half
    // (the prior applies to those only: see LearnedSpinPrior).
    std::map<int, const MeasuredBounce*> first;
    for (const MeasuredBounce& b : train_b)
      if (!first.count(b.throw_id) || b.t_ms < first[b.throw_id]->t_ms) first[b.throw_id] = &b;
    std::vector<Eigen::Vector3d> v, kw;
    const int k = regs.feature_point;
    for (const auto& [id, b] : first) {
      if (b->half != TableHalf::kRobot) continue;  // served balls keep the estimator's prior
      const std::vector<WorldPoint>& pts = points->at(id);
      if (static_cast<int>(pts.size()) < k || !(b->t_ms > pts[static_cast<size_t>(k - 1)].t_ms)) continue;
      const FlightEstimate e = EstimateFlight(regs.physics, pts.data(), k, regs.estimator);
      if (!e.ok) continue;
      v.push_back(e.state.v_mps);
      kw.push_back(regs.physics.ball.k_magnus_per_rad * b->before.w_radps);
    }
    const SpinPriorScores sp = FitSpinPrior(v, kw, o.min_class_throws, &regs.spin_prior);
    std::ostringstream ss;
    ss.precision(2);
    if (regs.spin_prior.active) {
      ss << "learned from " << sp.throws << " training throws (kw against the point-" << k
         << " velocity; R^2 x/y/z " << std::fixed << sp.r2.x() << " / " << sp.r2.y() << " / " << sp.r2.z()
         << ", sd " << std::setprecision(3) << sp.sd_per_s.x() << " / " << sp.sd_per_s.y() << " / "
         << sp.sd_per_s.z() << " 1/s)";
      for (int a = 0; a < 3; ++a) file.spin_prior_r2[static_cast<size_t>(a)] = sp.r2(a);
    } else {
      ss << "the estimator's (" << sp.throws << " training throws with a measured first bounce, fewer than "
         << std::max(o.min_class_throws, 8) << ")";
    }
    file.spin_prior_source = ss.str();
  }

  // Features of every throw.
  std::map<int, Sample> samples;
  int physics_failed = 0;
  for (const DatasetRow& row : ds.rows) {
    const PlaneFeatures f{row.x2,   row.y2,   row.z2,   row.x11,  row.y11,    row.z11,
                          row.vx11, row.vy11, row.vz11, row.az11, row.az_vy11};
    Sample s;
    s.target[0] = row.z_hit;
    s.target[1] = row.t_hit_ms;
    s.target[2] = row.x_hit;
    if (o.hybrid) {
      auto it = points->find(row.throw_id);
      if (it == points->end())
        return Error{DatasetPointsPath(ds.path) + ": no points for throw " + std::to_string(row.throw_id) +
                     " of the dataset"};
      const PhysicsPrediction ph = PredictPhysics(regs, it->second.data(), static_cast<int>(it->second.size()));
      physics_failed += !ph.prediction.ok;
      s.x = MakeFeatures(f, o.y_hp_cm, &ph);
    } else {
      s.x = MakeFeatures(f, o.y_hp_cm, nullptr);
    }
    samples[row.throw_id] = s;
  }
  file.counts["physics_failed"] = physics_failed;

  for (int c = 0; c < kSpinClassCount; ++c) {
    const SpinClass spin = static_cast<SpinClass>(c);
    const std::string cls = ToString(spin);
    const int count = static_cast<int>(ids[static_cast<size_t>(c)].size());
    file.counts[cls + "_throws"] = count;
    if (count < o.min_class_throws) {
      if (spin == SpinClass::kNone) continue;  // spin "none" uses the topspin models
      return Error{ds.path + ": spin class '" + cls + "' has " + std::to_string(count) + " throws, fewer than the " +
                   std::to_string(o.min_class_throws) + " needed to fit its models (--min-throws)"};
    }
    const Split& split = splits[static_cast<size_t>(c)];
    file.split[cls + "_train"] = split.train;
    file.split[cls + "_test"] = split.test;
    file.counts[cls + "_train"] = static_cast<int>(split.train.size());
    file.counts[cls + "_test"] = static_cast<int>(split.test.size());
    regs.has_class[static_cast<size_t>(c)] = true;
    ClassModels& cm = regs.models[static_cast<size_t>(c)];

    struct Job {
      const char* name;
      const std::vector<Feature>* features;
      int target;
      double huber;
      LinearModel* model;
    };
    std::vector<Job> jobs = {{"paper.z_hp", &paper_features, 0, o.huber_z_cm, &cm.paper_z_hp},
                             {"paper.t_h", &paper_features, 1, o.huber_t_ms, &cm.paper_t_h}};
    if (o.hybrid) {
      jobs.push_back({"hybrid.z_hp", &HybridZtFeatures(), 0, o.huber_z_cm, &cm.hybrid_z_hp});
      jobs.push_back({"hybrid.t_h", &HybridZtFeatures(), 1, o.huber_t_ms, &cm.hybrid_t_h});
      jobs.push_back({"hybrid.x_hp", &HybridXFeatures(), 2, o.huber_x_cm, &cm.hybrid_x_hp});
    }
    for (const Job& job : jobs) {
      std::vector<const Sample*> train, test;
      for (int id : split.train)
        if (Usable(samples[id], *job.features)) train.push_back(&samples[id]);
      for (int id : split.test)
        if (Usable(samples[id], *job.features)) test.push_back(&samples[id]);
      const std::string what = ds.path + ": spin class '" + cls + "', model " + job.name;
      if (static_cast<int>(train.size()) < o.min_class_throws)
        return Error{what + ": " + std::to_string(train.size()) + " training throws with all features (of " +
                     std::to_string(split.train.size()) + "), fewer than " + std::to_string(o.min_class_throws)};
      LinearFitOptions lo;
      lo.robust = o.robust;
      lo.huber_delta = job.huber;
      auto fit = FitOn(train, *job.features, job.target, lo);
      if (!fit) return Error{what + ": " + fit.error().message};
      *job.model = ToModel(*job.features, *fit);
      ModelScores sc;
      sc.train = AbsErrorStats(Errors(*job.model, train, job.target));
      sc.test = AbsErrorStats(Errors(*job.model, test, job.target));
      if (o.folds >= 2 && static_cast<int>(train.size()) >= 2 * o.folds) {
        const std::vector<int> fold = FoldAssignment(static_cast<int>(train.size()), o.folds, o.seed);
        std::vector<double> fold_mae;
        for (int k = 0; k < o.folds; ++k) {
          std::vector<const Sample*> in, out;
          for (size_t i = 0; i < train.size(); ++i) (fold[i] == k ? out : in).push_back(train[i]);
          auto f = FitOn(in, *job.features, job.target, lo);
          if (!f) return Error{what + ": cross-validation fold " + std::to_string(k + 1) + ": " + f.error().message};
          fold_mae.push_back(AbsErrorStats(Errors(ToModel(*job.features, *f), out, job.target)).mae);
        }
        double mean = 0, var = 0;
        for (double m : fold_mae) mean += m / o.folds;
        for (double m : fold_mae) var += (m - mean) * (m - mean) / (o.folds - 1);
        sc.cv_mae = mean;
        sc.cv_sd = std::sqrt(var);
        sc.folds = o.folds;
      }
      file.scores[cls + "." + job.name] = sc;
    }
  }
  regs.primary = o.hybrid ? o.primary : PredictorKind::kPaper;
  return file;
}

}  // namespace spinstrike
