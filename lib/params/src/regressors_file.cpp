// regressors.yml and physics.yml (OpenCV FileStorage YAML), validated completely on load.
#include <algorithm>
#include <cmath>

#include "spinstrike/params.hpp"

namespace spinstrike {

ErrorStats AbsErrorStats(const std::vector<double>& errors) {
  ErrorStats s;
  double sum_abs = 0, sum = 0, sum2 = 0;
  for (double e : errors) {
    if (!std::isfinite(e)) continue;
    ++s.n;
    sum_abs += std::abs(e);
    sum += e;
    sum2 += e * e;
  }
  if (s.n == 0) {
    s.mae = s.sd = std::nan("");
    return s;
  }
  s.mae = sum_abs / s.n;
  const double mean = sum / s.n;
  s.sd = s.n > 1 ? std::sqrt(std::max(0.0, (sum2 - s.n * mean * mean) / (s.n - 1))) : 0.0;
  return s;
}
namespace {

const char* kModelNames[] = {"z_hp", "t_h", "x_hp"};

void WriteModel(cv::FileStorage& fs, const std::string& name, const LinearModel& m, const ModelScores* s) {
  fs << name << "{";
  fs << "features" << "[";
  for (Feature f : m.features) fs << ToString(f);
  fs << "]";
  fs << "coef" << m.coef;
  if (!m.se.empty()) fs << "se" << m.se;
  if (s != nullptr) {
    fs << "train_n" << s->train.n << "train_mae" << s->train.mae << "train_sd" << s->train.sd;
    if (s->test.n > 0) fs << "test_n" << s->test.n << "test_mae" << s->test.mae << "test_sd" << s->test.sd;
    if (s->folds > 0) fs << "cv_folds" << s->folds << "cv_mae" << s->cv_mae << "cv_sd" << s->cv_sd;
  }
  fs << "}";
}

LinearModel ReadModel(NodeReader& rd, const cv::FileNode& parent, const std::string& key, const std::string& path,
                      ModelScores* scores) {
  LinearModel m;
  const cv::FileNode n = parent[key];
  if (n.empty() || n.isNone()) {
    rd.Fail(path, "missing model");
    return m;
  }
  if (!n.isMap()) {  // operator[] on a scalar throws (found by fuzz_models)
    rd.Fail(path, "expected a map (features, coef, ...)");
    return m;
  }
  rd.RejectUnknownKeys(n, path,
                       {"features", "coef", "se", "train_n", "train_mae", "train_sd", "test_n", "test_mae", "test_sd",
                        "cv_folds", "cv_mae", "cv_sd"});
  const cv::FileNode f = n["features"];
  if (!f.isSeq()) {
    rd.Fail(path + ".features", "missing, expected a list of feature names");
  } else {
    for (const auto& item : f) {
      Feature feature;
      if (!item.isString() || !FeatureFromString(item.string(), &feature)) {
        std::string known;
        for (int i = 0; i < kFeatureCount; ++i) known += std::string(i ? ", " : "") + ToString(static_cast<Feature>(i));
        rd.Fail(path + ".features", "unknown feature '" + (item.isString() ? item.string() : std::string("?")) +
                                        "' (known: " + known + ")");
        continue;
      }
      m.features.push_back(feature);
    }
  }
  m.coef = rd.Numbers(n, "coef", path + ".coef", {}, true);
  m.se = rd.Numbers(n, "se", path + ".se", {});
  if (!m.coef.empty() && m.coef.size() != m.features.size() + 1)
    rd.Fail(path + ".coef", "expected " + std::to_string(m.features.size() + 1) + " numbers (bias + one per feature), got " +
                                std::to_string(m.coef.size()));
  if (!m.se.empty() && m.se.size() != m.coef.size())
    rd.Fail(path + ".se", "expected as many numbers as coef (" + std::to_string(m.coef.size()) + ")");
  if (scores != nullptr) {
    scores->train.n = rd.Integer(n, "train_n", path + ".train_n", 0);
    scores->train.mae = rd.Number(n, "train_mae", path + ".train_mae", 0);
    scores->train.sd = rd.Number(n, "train_sd", path + ".train_sd", 0);
    scores->test.n = rd.Integer(n, "test_n", path + ".test_n", 0);
    scores->test.mae = rd.Number(n, "test_mae", path + ".test_mae", 0);
    scores->test.sd = rd.Number(n, "test_sd", path + ".test_sd", 0);
    scores->folds = rd.Integer(n, "cv_folds", path + ".cv_folds", 0);
    scores->cv_mae = rd.Number(n, "cv_mae", path + ".cv_mae", 0);
    scores->cv_sd = rd.Number(n, "cv_sd", path + ".cv_sd", 0);
  }
  return m;
}

void WritePhysicsNode(cv::FileStorage& fs, const PhysicsParams& p, const std::string& source) {
  fs << "physics" << "{";
  if (!source.empty()) fs << "source" << source;
  fs << "k_drag_per_m" << p.ball.k_drag_per_m << "k_magnus_per_rad" << p.ball.k_magnus_per_rad;
  fs << "restitution" << p.table.restitution << "friction" << p.table.friction;
  fs << "radius_mm" << p.ball.radius_m * 1000.0 << "gravity_mps2" << p.ball.gravity_mps2;
  fs << "spin_decay_per_s" << p.ball.spin_decay_per_s;
  fs << "}";
}

PhysicsParams ReadPhysicsNode(NodeReader& rd, const cv::FileNode& root, const std::string& key, bool required,
                              std::string* source) {
  PhysicsParams p;
  const cv::FileNode n = root[key];
  if (n.empty() || n.isNone()) {
    if (required) rd.Fail(key, "missing");
    return p;
  }
  rd.RejectUnknownKeys(n, key,
                       {"source", "k_drag_per_m", "k_magnus_per_rad", "restitution", "friction", "radius_mm",
                        "gravity_mps2", "spin_decay_per_s", "k_drag_sd", "k_magnus_sd", "restitution_sd",
                        "friction_sd"});
  if (source != nullptr) *source = rd.Text(n, "source", key + ".source", "");
  p.ball.k_drag_per_m = rd.Number(n, "k_drag_per_m", key + ".k_drag_per_m", p.ball.k_drag_per_m, true);
  p.ball.k_magnus_per_rad = rd.Number(n, "k_magnus_per_rad", key + ".k_magnus_per_rad", p.ball.k_magnus_per_rad, true);
  p.table.restitution = rd.Number(n, "restitution", key + ".restitution", p.table.restitution, true);
  p.table.friction = rd.Number(n, "friction", key + ".friction", p.table.friction, true);
  p.ball.radius_m = rd.Number(n, "radius_mm", key + ".radius_mm", 20.0) / 1000.0;
  p.ball.gravity_mps2 = rd.Number(n, "gravity_mps2", key + ".gravity_mps2", p.ball.gravity_mps2);
  p.ball.spin_decay_per_s = rd.Number(n, "spin_decay_per_s", key + ".spin_decay_per_s", 0.0);
  if (!(p.ball.k_drag_per_m >= 0 && p.ball.k_drag_per_m < 1)) rd.Fail(key + ".k_drag_per_m", "expected 0..1 per m");
  if (!(p.ball.k_magnus_per_rad >= 0 && p.ball.k_magnus_per_rad < 0.1))
    rd.Fail(key + ".k_magnus_per_rad", "expected 0..0.1 per rad");
  if (!(p.table.restitution > 0 && p.table.restitution <= 1)) rd.Fail(key + ".restitution", "expected (0, 1]");
  if (!(p.table.friction >= 0 && p.table.friction <= 2)) rd.Fail(key + ".friction", "expected 0..2");
  if (!(p.ball.radius_m > 0.005 && p.ball.radius_m < 0.05)) rd.Fail(key + ".radius_mm", "expected 5..50 mm");
  return p;
}

}  // namespace

Status SaveRegressors(const std::string& path, const RegressorsFile& f) {
  const Regressors& r = f.regs;
  return WriteParamFile(path, kRegressorsFormat, kRegressorsVersion, [&](cv::FileStorage& fs) {
    WriteProvenance(fs, f.provenance);
    fs << "dataset" << f.dataset << "dataset_hash" << f.dataset_hash;
    fs << "y_hp_cm" << r.y_hp_cm << "feature_point" << r.feature_point;
    fs << "primary" << ToString(r.primary) << "none_uses" << ToString(r.none_uses);
    WritePhysicsNode(fs, r.physics, f.physics_source);
    fs << "estimator" << "{" << "position_sd_cm" << r.estimator.position_sd_cm << "kw_prior_sd_per_s"
       << r.estimator.kw_prior_sd_per_s << "kw_prior_along_sd_per_s" << r.estimator.kw_prior_along_sd_per_s
       << "kw_prior_vertical_sd_per_s" << r.estimator.kw_prior_vertical_sd_per_s << "max_iterations" << r.estimator.max_iterations << "step_ms"
       << r.estimator.step_ms << "}";
    // The learned bounce: per half, the 3 x 7 correction row by row (docs/predict.md).
    fs << "bounce" << "{";
    if (!f.bounce_source.empty()) fs << "source" << f.bounce_source;
    for (int h = 0; h < kTableHalfCount; ++h) {
      const BounceCorrection& b = r.learned_bounce[static_cast<size_t>(h)];
      const BounceScores& sc = f.bounce_scores[static_cast<size_t>(h)];
      fs << ToString(static_cast<TableHalf>(h)) << "{" << "active" << (b.active ? 1 : 0);
      if (b.active) {
        std::vector<double> coef;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 7; ++j) coef.push_back(b.coef(i, j));
        fs << "bounces" << b.bounces << "coef" << coef;
      }
      fs << "train_n" << sc.train_n << "test_n" << sc.test_n << "train_nakashima_cm_s" << sc.train_nakashima_cm_s
         << "train_learned_cm_s" << sc.train_learned_cm_s << "test_nakashima_cm_s" << sc.test_nakashima_cm_s
         << "test_learned_cm_s" << sc.test_learned_cm_s << "contact_gap_cm" << sc.contact_gap_cm << "}";
    }
    fs << "}";
    fs << "spin_prior" << "{";
    if (!f.spin_prior_source.empty()) fs << "source" << f.spin_prior_source;
    fs << "active" << (r.spin_prior.active ? 1 : 0);
    if (r.spin_prior.active) {
      std::vector<double> coef;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) coef.push_back(r.spin_prior.coef(i, j));
      fs << "throws" << r.spin_prior.throws << "coef" << coef << "sd_per_s"
         << std::vector<double>{r.spin_prior.sd_per_s.x(), r.spin_prior.sd_per_s.y(), r.spin_prior.sd_per_s.z()}
         << "r2" << std::vector<double>(f.spin_prior_r2.begin(), f.spin_prior_r2.end());
    }
    fs << "}";
    fs << "refine" << "{" << "deadline_ms" << r.refine.deadline_ms << "min_post_bounce_points"
       << r.refine.min_post_bounce_points << "bounce_guard_ms" << r.refine.bounce_guard_ms << "}";
    fs << "settings" << "{" << "test_fraction" << f.test_fraction << "seed" << static_cast<double>(f.seed) << "folds"
       << f.folds << "robust" << (f.robust ? 1 : 0) << "}";
    fs << "counts" << "{";
    for (const auto& [k, v] : f.counts) fs << k << v;
    fs << "}";
    fs << "split" << "{";  // keys <class>_train, <class>_test
    for (const auto& [k, ids] : f.split) fs << k << ids;
    fs << "}";
    fs << "models" << "{";
    for (int c = 0; c < kSpinClassCount; ++c) {
      if (!r.has_class[static_cast<size_t>(c)]) continue;
      const std::string cls = ToString(static_cast<SpinClass>(c));
      const ClassModels& m = r.models[static_cast<size_t>(c)];
      auto scores = [&](const std::string& key) -> const ModelScores* {
        auto it = f.scores.find(key);
        return it == f.scores.end() ? nullptr : &it->second;
      };
      fs << cls << "{";
      fs << "paper" << "{";
      WriteModel(fs, "z_hp", m.paper_z_hp, scores(cls + ".paper.z_hp"));
      WriteModel(fs, "t_h", m.paper_t_h, scores(cls + ".paper.t_h"));
      fs << "}";
      if (!m.hybrid_z_hp.empty()) {
        fs << "hybrid" << "{";
        WriteModel(fs, "z_hp", m.hybrid_z_hp, scores(cls + ".hybrid.z_hp"));
        WriteModel(fs, "t_h", m.hybrid_t_h, scores(cls + ".hybrid.t_h"));
        WriteModel(fs, "x_hp", m.hybrid_x_hp, scores(cls + ".hybrid.x_hp"));
        fs << "}";
      }
      fs << "}";
    }
    fs << "}";
  });
}

Result<RegressorsFile> LoadRegressors(const std::string& path) {
  auto pf = OpenParamFile(path, kRegressorsFormat, {kRegressorsVersion});
  if (!pf) return pf.error();
  const cv::FileNode root = pf->fs.root();
  NodeReader rd(path);
  rd.RejectUnknownKeys(root, "",
                       {"format", "version", "description", "provenance", "dataset", "dataset_hash", "y_hp_cm",
                        "feature_point", "primary", "none_uses", "physics", "bounce", "spin_prior", "estimator", "refine",
                        "settings", "counts", "split", "models"});
  RegressorsFile f;
  Regressors& r = f.regs;
  f.dataset = rd.Text(root, "dataset", "dataset", "");
  f.dataset_hash = rd.Text(root, "dataset_hash", "dataset_hash", "");
  r.y_hp_cm = rd.Number(root, "y_hp_cm", "y_hp_cm", r.y_hp_cm, true);
  if (std::isfinite(r.y_hp_cm) && std::fabs(r.y_hp_cm) > 1000)
    rd.Fail("y_hp_cm", "expected a hitting plane within 1000 cm of the table's end line");
  r.feature_point = rd.Integer(root, "feature_point", "feature_point", 11);
  if (r.feature_point < 3 || r.feature_point > kMaxEstimatorPoints) rd.Fail("feature_point", "expected 3..128");
  const std::string primary = rd.Text(root, "primary", "primary", "paper");
  if (!PredictorKindFromString(primary, &r.primary)) rd.Fail("primary", "expected paper, physics or hybrid");
  const std::string none_uses = rd.Text(root, "none_uses", "none_uses", "top");
  if (!SpinClassFromString(none_uses, &r.none_uses) || r.none_uses == SpinClass::kNone)
    rd.Fail("none_uses", "expected top or back");
  r.physics = ReadPhysicsNode(rd, root, "physics", false, &f.physics_source);
  if (const cv::FileNode b = root["bounce"]; !b.empty() && !b.isNone()) {
    if (!b.isMap()) {
      rd.Fail("bounce", "expected a map with robot and launcher");
    } else {
      rd.RejectUnknownKeys(b, "bounce", {"source", "robot", "launcher"});
      f.bounce_source = rd.Text(b, "source", "bounce.source", "");
      for (int h = 0; h < kTableHalfCount; ++h) {
        const std::string name = ToString(static_cast<TableHalf>(h));
        const std::string key = "bounce." + name;
        const cv::FileNode n = b[name];
        if (n.empty() || n.isNone()) continue;
        if (!n.isMap()) {
          rd.Fail(key, "expected a map (active, coef, ...)");
          continue;
        }
        rd.RejectUnknownKeys(n, key,
                             {"active", "bounces", "coef", "train_n", "test_n", "train_nakashima_cm_s",
                              "train_learned_cm_s", "test_nakashima_cm_s", "test_learned_cm_s", "contact_gap_cm"});
        BounceCorrection& c = r.learned_bounce[static_cast<size_t>(h)];
        BounceScores& sc = f.bounce_scores[static_cast<size_t>(h)];
        const int active = rd.Integer(n, "active", key + ".active", 0, true);
        if (active != 0 && active != 1) rd.Fail(key + ".active", "expected 0 or 1");
        c.active = active == 1;
        sc.train_n = rd.Integer(n, "train_n", key + ".train_n", 0);
        sc.test_n = rd.Integer(n, "test_n", key + ".test_n", 0);
        for (auto [k, v] : {std::pair{"train_nakashima_cm_s", &sc.train_nakashima_cm_s},
                            {"train_learned_cm_s", &sc.train_learned_cm_s},
                            {"test_nakashima_cm_s", &sc.test_nakashima_cm_s},
                            {"test_learned_cm_s", &sc.test_learned_cm_s}, {"contact_gap_cm", &sc.contact_gap_cm}}) {
          const cv::FileNode x = n[k];  // NaN where not measured (no test bounces)
          *v = x.isReal() || x.isInt() ? static_cast<double>(x) : std::nan("");
        }
        if (!c.active) continue;
        c.bounces = rd.Integer(n, "bounces", key + ".bounces", 0, true);
        const std::vector<double> coef = rd.Numbers(n, "coef", key + ".coef", {}, true);
        if (coef.size() != 21) {
          rd.Fail(key + ".coef", "expected 21 numbers (v x, y, z after the bounce x [1, v, r w] before it), got " +
                                     std::to_string(coef.size()));
          continue;
        }
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 7; ++j) c.coef(i, j) = coef[static_cast<size_t>(7 * i + j)];
        // A correction is small next to the bounce itself (a change of a few m/s at most).
        if (!(c.coef.cwiseAbs().maxCoeff() <= 20.0)) rd.Fail(key + ".coef", "expected |values| <= 20");
      }
    }
  }
  if (const cv::FileNode sp = root["spin_prior"]; !sp.empty() && !sp.isNone()) {
    if (!sp.isMap()) {
      rd.Fail("spin_prior", "expected a map (active, coef, sd_per_s, ...)");
    } else {
      rd.RejectUnknownKeys(sp, "spin_prior", {"source", "active", "throws", "coef", "sd_per_s", "r2"});
      f.spin_prior_source = rd.Text(sp, "source", "spin_prior.source", "");
      const int active = rd.Integer(sp, "active", "spin_prior.active", 0, true);
      if (active != 0 && active != 1) rd.Fail("spin_prior.active", "expected 0 or 1");
      LearnedSpinPrior& p = r.spin_prior;
      p.active = active == 1;
      if (p.active) {
        p.throws = rd.Integer(sp, "throws", "spin_prior.throws", 0, true);
        const std::vector<double> coef = rd.Numbers(sp, "coef", "spin_prior.coef", {}, true);
        const std::vector<double> sd = rd.Numbers(sp, "sd_per_s", "spin_prior.sd_per_s", {}, true);
        const std::vector<double> r2 = rd.Numbers(sp, "r2", "spin_prior.r2", {0, 0, 0});
        if (coef.size() != 12) {
          rd.Fail("spin_prior.coef", "expected 12 numbers (kw x, y, z x [1, v_x, v_y, v_z]), got " + std::to_string(coef.size()));
        } else {
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 4; ++j) p.coef(i, j) = coef[static_cast<size_t>(4 * i + j)];
          if (!(p.coef.cwiseAbs().maxCoeff() <= 10.0)) rd.Fail("spin_prior.coef", "expected |values| <= 10");
        }
        if (sd.size() != 3 || !(sd[0] > 0 && sd[1] > 0 && sd[2] > 0 && sd[0] <= 10 && sd[1] <= 10 && sd[2] <= 10))
          rd.Fail("spin_prior.sd_per_s", "expected 3 numbers in (0, 10] (1/s)");
        else
          p.sd_per_s = {sd[0], sd[1], sd[2]};
        if (r2.size() == 3) f.spin_prior_r2 = {r2[0], r2[1], r2[2]};
      }
    }
  }
  if (const cv::FileNode e = root["estimator"]; !e.empty() && !e.isNone()) {
    rd.RejectUnknownKeys(e, "estimator",
                         {"position_sd_cm", "kw_prior_sd_per_s", "kw_prior_along_sd_per_s", "kw_prior_vertical_sd_per_s",
                          "max_iterations", "step_ms"});
    r.estimator.position_sd_cm = rd.Number(e, "position_sd_cm", "estimator.position_sd_cm", r.estimator.position_sd_cm);
    r.estimator.kw_prior_sd_per_s =
        rd.Number(e, "kw_prior_sd_per_s", "estimator.kw_prior_sd_per_s", r.estimator.kw_prior_sd_per_s);
    r.estimator.kw_prior_along_sd_per_s = rd.Number(e, "kw_prior_along_sd_per_s", "estimator.kw_prior_along_sd_per_s",
                                                    r.estimator.kw_prior_along_sd_per_s);
    r.estimator.kw_prior_vertical_sd_per_s = rd.Number(e, "kw_prior_vertical_sd_per_s",
                                                       "estimator.kw_prior_vertical_sd_per_s",
                                                       r.estimator.kw_prior_vertical_sd_per_s);
    r.estimator.max_iterations = rd.Integer(e, "max_iterations", "estimator.max_iterations", r.estimator.max_iterations);
    r.estimator.step_ms = rd.Number(e, "step_ms", "estimator.step_ms", r.estimator.step_ms);
    for (const std::string& why : r.estimator.Validate()) rd.Fail("estimator", why);
  }
  if (const cv::FileNode e = root["refine"]; !e.empty() && !e.isNone()) {
    rd.RejectUnknownKeys(e, "refine", {"deadline_ms", "min_post_bounce_points", "bounce_guard_ms"});
    r.refine.deadline_ms = rd.Number(e, "deadline_ms", "refine.deadline_ms", r.refine.deadline_ms);
    r.refine.min_post_bounce_points =
        rd.Integer(e, "min_post_bounce_points", "refine.min_post_bounce_points", r.refine.min_post_bounce_points);
    r.refine.bounce_guard_ms = rd.Number(e, "bounce_guard_ms", "refine.bounce_guard_ms", r.refine.bounce_guard_ms);
    for (const std::string& why : r.refine.Validate()) rd.Fail("refine", why);
  }
  if (const cv::FileNode s = root["settings"]; !s.empty() && !s.isNone()) {
    rd.RejectUnknownKeys(s, "settings", {"test_fraction", "seed", "folds", "robust"});
    f.test_fraction = rd.Number(s, "test_fraction", "settings.test_fraction", 0);
    f.seed = static_cast<std::uint64_t>(rd.Number(s, "seed", "settings.seed", 0));
    f.folds = rd.Integer(s, "folds", "settings.folds", 0);
    f.robust = rd.Integer(s, "robust", "settings.robust", 0) != 0;
  }
  if (const cv::FileNode c = root["counts"]; c.isMap())
    for (const auto& item : c) f.counts[item.name()] = item.isInt() ? static_cast<int>(item) : 0;
  if (const cv::FileNode s = root["split"]; s.isMap()) {
    for (const auto& item : s) {
      std::vector<int> ids;
      for (double v : rd.Numbers(s, item.name(), "split." + item.name(), {})) ids.push_back(static_cast<int>(v));
      f.split[item.name()] = ids;
    }
  }
  const cv::FileNode models = root["models"];
  if (!models.isMap()) {
    rd.Fail("models", "missing, expected a map with top and back");
  } else {
    rd.RejectUnknownKeys(models, "models", {"top", "back", "none"});
    for (int c = 0; c < kSpinClassCount; ++c) {
      const std::string cls = ToString(static_cast<SpinClass>(c));
      const cv::FileNode m = models[cls];
      if (m.empty() || m.isNone()) {
        if (c != static_cast<int>(SpinClass::kNone)) rd.Fail("models." + cls, "missing");
        continue;
      }
      if (!m.isMap()) {
        rd.Fail("models." + cls, "expected a map with paper (and hybrid)");
        continue;
      }
      rd.RejectUnknownKeys(m, "models." + cls, {"paper", "hybrid"});
      ClassModels& cm = r.models[static_cast<size_t>(c)];
      r.has_class[static_cast<size_t>(c)] = true;
      const cv::FileNode paper = m["paper"];
      const std::string base = "models." + cls;
      if (!paper.isMap()) {
        rd.Fail(base + ".paper", "missing");
      } else {
        rd.RejectUnknownKeys(paper, base + ".paper", {"z_hp", "t_h"});
        cm.paper_z_hp = ReadModel(rd, paper, "z_hp", base + ".paper.z_hp", &f.scores[cls + ".paper.z_hp"]);
        cm.paper_t_h = ReadModel(rd, paper, "t_h", base + ".paper.t_h", &f.scores[cls + ".paper.t_h"]);
      }
      const cv::FileNode hybrid = m["hybrid"];
      if (!hybrid.empty() && !hybrid.isNone() && !hybrid.isMap()) {
        rd.Fail(base + ".hybrid", "expected a map with z_hp, t_h and x_hp");
      } else if (!hybrid.empty() && !hybrid.isNone()) {
        rd.RejectUnknownKeys(hybrid, base + ".hybrid", {"z_hp", "t_h", "x_hp"});
        LinearModel* targets[] = {&cm.hybrid_z_hp, &cm.hybrid_t_h, &cm.hybrid_x_hp};
        for (int k = 0; k < 3; ++k)
          *targets[k] = ReadModel(rd, hybrid, kModelNames[k], base + ".hybrid." + kModelNames[k],
                                  &f.scores[cls + ".hybrid." + kModelNames[k]]);
      }
    }
    if (r.primary == PredictorKind::kHybrid)
      for (int c = 0; c < 2; ++c)
        if (r.has_class[static_cast<size_t>(c)] && r.models[static_cast<size_t>(c)].hybrid_z_hp.empty())
          rd.Fail("primary", std::string("hybrid, but models.") + ToString(static_cast<SpinClass>(c)) + ".hybrid is missing");
  }
  if (!rd.ok()) return rd.ToError();
  return f;
}

Status SavePhysics(const std::string& path, const PhysicsFile& f) {
  return WriteParamFile(path, kPhysicsFormat, kPhysicsVersion, [&](cv::FileStorage& fs) {
    WriteProvenance(fs, f.provenance);
    WritePhysicsNode(fs, f.physics, "fit-physics");
    fs << "uncertainty" << "{" << "k_drag_sd" << f.k_drag_sd << "k_magnus_sd" << f.k_magnus_sd << "restitution_sd"
       << f.restitution_sd << "friction_sd" << f.friction_sd << "}";
    fs << "flights" << f.flights << "points" << f.points << "rms_cm" << f.rms_cm;
  });
}

Result<PhysicsFile> LoadPhysics(const std::string& path) {
  auto pf = OpenParamFile(path, kPhysicsFormat, {kPhysicsVersion});
  if (!pf) return pf.error();
  const cv::FileNode root = pf->fs.root();
  NodeReader rd(path);
  rd.RejectUnknownKeys(root, "", {"format", "version", "provenance", "physics", "uncertainty", "flights", "points", "rms_cm"});
  PhysicsFile f;
  f.physics = ReadPhysicsNode(rd, root, "physics", true, nullptr);
  if (const cv::FileNode u = root["uncertainty"]; u.isMap()) {
    f.k_drag_sd = rd.Number(u, "k_drag_sd", "uncertainty.k_drag_sd", 0);
    f.k_magnus_sd = rd.Number(u, "k_magnus_sd", "uncertainty.k_magnus_sd", 0);
    f.restitution_sd = rd.Number(u, "restitution_sd", "uncertainty.restitution_sd", 0);
    f.friction_sd = rd.Number(u, "friction_sd", "uncertainty.friction_sd", 0);
  }
  f.flights = rd.Integer(root, "flights", "flights", 0);
  f.points = rd.Integer(root, "points", "points", 0);
  f.rms_cm = rd.Number(root, "rms_cm", "rms_cm", 0);
  if (!rd.ok()) return rd.ToError();
  return f;
}

}  // namespace spinstrike
