// spinstrike fit-regressors — the paper's Eq. 7/8 per spin class plus the hybrid models.
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "spinstrike/fit.hpp"

namespace spinstrike::cli {
namespace {

void RegisterFitRegressors(CLI::App& app, Runner& runner) {
  struct Args {
    std::string dataset, out, report, physics, features, primary = "hybrid";
    double test_fraction = 0.23, y_hp = table::kDefaultHittingPlaneYCm, deadline_ms = 100.0, kw_along_sd = 0.0,
           kw_vertical_sd = 0.0;
    std::string position_sd = "auto", bounce = "learned", spin_prior = "estimator";
    long long seed = 1;
    int folds = 5, min_throws = 30, min_bounces = 12;
    bool robust = false, no_hybrid = false;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "fit-regressors",
      "Fit the paper's linear predictors (Eq. 7 z_hp, Eq. 8 T_h; x_hp is Eq. 6) per spin class, and the hybrid\n"
      "models on physics-informed features (needs the dataset's _points.csv). Writes regressors.yml\n"
      "(format spinstrike-regressors v1: coefficients, standard errors, split, CV scores, provenance)\n"
      "and prints the test errors per class. Keys: docs/predict.md.\n"
      "Example: spinstrike fit-regressors --dataset out/dataset.csv --physics out/physics.yml --out out/regressors.yml");
  sub->add_option("--dataset", args->dataset, "Dataset CSV (extract-dataset)")->required();
  sub->add_option("--out", args->out, "regressors.yml to write")->required();
  sub->add_option("--report", args->report, "Folder for the fit report (Markdown)");
  sub->add_option("--physics", args->physics, "physics.yml from fit-physics (default: PHYSICS.md constants)");
  sub->add_option("--test-fraction", args->test_fraction, "Share of each class held out for testing")
      ->check(CLI::Range(0.0, 0.89));
  sub->add_option("--seed", args->seed, "Seed of the train/test split and folds")->check(CLI::NonNegativeNumber);
  sub->add_option("--folds", args->folds, "k of the k-fold cross-validation (0: none)")->check(CLI::Range(0, 50));
  sub->add_option("--min-throws", args->min_throws, "Fewest throws a spin class needs to be fitted")
      ->check(CLI::Range(8, 1000000));
  sub->add_option("--y-hp", args->y_hp, "Hitting plane y (cm) of the dataset's labels");
  sub->add_option("--features", args->features,
                  "Comma-separated features of the paper models (default z11,y11,vz11,vy11,az_vy11)");
  sub->add_option("--primary", args->primary, "Predictor filling x_hp/z_hp/t_h_ms: paper, physics or hybrid")
      ->check(CLI::IsMember({"paper", "physics", "hybrid"}));
  sub->add_option("--deadline-ms", args->deadline_ms, "Refinement commit deadline before contact (ms)")
      ->check(CLI::Range(0.0, 2000.0));
  sub->add_option("--kw-prior-along-sd", args->kw_along_sd,
                  "Physics estimator: prior sd (1/s) of k_M w along the flight direction (0: as the other components)")
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--kw-prior-vertical-sd", args->kw_vertical_sd,
                  "Physics estimator: prior sd (1/s) of the vertical k_M w (sidespin; 0: as the other components)")
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--position-sd-cm", args->position_sd,
                  "Physics estimator: noise of the points per axis (cm), weighed against its spin prior; auto "
                  "(default): measured on the dataset (median fit_rms_cm / sqrt(3))")
      ->check(CLI::IsMember({"auto"}) | CLI::Range(0.01, 10.0));
  sub->add_option("--bounce", args->bounce,
                  "Table bounce of the physics predictors: learned (default: the Nakashima bounce corrected per table "
                  "half from the training throws' own bounces) or nakashima")
      ->check(CLI::IsMember({"learned", "nakashima"}));
  sub->add_option("--spin-prior", args->spin_prior,
                  "Spin prior of the physics estimator: estimator (default: zero mean, the --kw-prior-* sds) or "
                  "learned (kw linear in the point-11 velocity, fitted on the training throws' whole pre-bounce "
                  "flights; on real flights better T_h and x at point 11, worse z: docs/predict.md)")
      ->check(CLI::IsMember({"learned", "estimator"}));
  sub->add_option("--min-bounces", args->min_bounces,
                  "Fewest training bounces on a table half for its learned correction (else Nakashima there)")
      ->check(CLI::Range(8, 1000000));
  sub->add_flag("--robust", args->robust, "Huber fits (Ceres) instead of least squares");
  sub->add_flag("--no-hybrid", args->no_hybrid, "Fit the paper models only (no points file needed)");
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      const std::string cmd = "fit-regressors";
      RegressorFitOptions o;
      o.test_fraction = args->test_fraction;
      o.seed = static_cast<std::uint64_t>(args->seed);
      o.folds = args->folds;
      o.robust = args->robust;
      o.min_class_throws = args->min_throws;
      o.y_hp_cm = args->y_hp;
      o.hybrid = !args->no_hybrid;
      o.refine.deadline_ms = args->deadline_ms;
      o.estimator.kw_prior_along_sd_per_s = args->kw_along_sd;
      o.estimator.kw_prior_vertical_sd_per_s = args->kw_vertical_sd;
      o.learn_bounce = args->bounce == "learned";
      o.learn_spin_prior = args->spin_prior == "learned";
      o.min_bounces = args->min_bounces;
      o.position_sd_from_data = args->position_sd == "auto";
      if (!o.position_sd_from_data) o.estimator.position_sd_cm = std::stod(args->position_sd);
      PredictorKindFromString(args->primary, &o.primary);
      if (!args->features.empty()) {
        std::stringstream ss(args->features);
        std::string name;
        while (std::getline(ss, name, ',')) {
          Feature f;
          if (!FeatureFromString(name, &f) || IsPhysicsFeature(f))
            return Fail(cmd, Error{"--features: unknown dataset feature '" + name +
                                   "' (known: z11, y11, vz11, vy11, az_vy11, x11, vx11, az11, x_eq6)"});
          o.paper_features.push_back(f);
        }
      }
      if (!args->physics.empty()) {
        auto ph = LoadPhysics(args->physics);
        if (!ph) return Fail(cmd, ph.error());
        o.physics = ph->physics;
        o.physics_source = args->physics + " (fnv1a64 " + HashFile(args->physics) + ")";
      } else {
        o.physics.ball.k_drag_per_m = 0.14;
        o.physics.ball.k_magnus_per_rad = 0.002;
        o.physics.table.restitution = 0.93;
        o.physics.table.friction = 0.25;
      }
      auto ds = ReadDataset(args->dataset);
      if (!ds) return Fail(cmd, ds.error());
      Result<ThrowPoints> points = ThrowPoints{};
      if (o.hybrid) {
        points = ReadThrowPoints(DatasetPointsPath(args->dataset));
        if (!points) return Fail(cmd, Error{points.error().message + " (the hybrid fit needs it; --no-hybrid fits the paper models only)"});
      }
      auto file = FitRegressors(*ds, o.hybrid ? &*points : nullptr, o);
      if (!file) return Fail(cmd, file.error());
      std::vector<std::string> inputs = {args->dataset};
      if (o.hybrid) inputs.push_back(DatasetPointsPath(args->dataset));
      if (!args->physics.empty()) inputs.push_back(args->physics);
      file->provenance = MakeProvenance(CommandLine(), inputs);
      if (Status s = SaveRegressors(args->out, *file); !s) return Fail(cmd, s.error());
      if (!args->report.empty())
        if (Status s = WriteFitReport(args->report, *file, *ds); !s) return Fail(cmd, s.error());
      std::cout << "fit-regressors: " << ds->rows.size() << " throws";
      for (const char* c : {"top", "back", "none"}) {
        auto tr = file->counts.find(std::string(c) + "_train");
        if (tr != file->counts.end())
          std::cout << ", " << c << " " << tr->second << " train / " << file->counts[std::string(c) + "_test"] << " test";
      }
      std::cout << "\n";
      for (const auto& [key, s] : file->scores)
        if (s.test.n > 0)
          std::cout << "  " << key << ": test mean |error| " << s.test.mae << " (sd " << s.test.sd << ", n " << s.test.n
                    << ")\n";
      std::cout << "  bounce: " << file->bounce_source << "\n";
      std::cout << "  spin prior: " << file->spin_prior_source << "\n";
      std::cout << "wrote: " << args->out << (args->report.empty() ? "" : " " + JoinPath(args->report, "fit-regressors.md"))
                << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(40, RegisterFitRegressors);

}  // namespace
}  // namespace spinstrike::cli
