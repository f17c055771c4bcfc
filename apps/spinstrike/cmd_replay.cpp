// spinstrike replay — a log through the runtime controller: one strike command per throw.
#include <iostream>
#include <set>

#include "cli.hpp"
#include "spinstrike/evaluate.hpp"

namespace spinstrike::cli {
namespace {

void RegisterReplay(CLI::App& app, Runner& runner) {
  struct Args {
    std::string detections, positions, params, out;
    std::string predictor = "refined";
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "replay",
      "Run the robot's runtime controller (spinstrike_runtime) frame by frame over a log, as the robot would,\n"
      "and write its strike commands, one row per throw that reached point 11: the predictions CSV of\n"
      "INTERFACES.md (throw,spin,spin_pred,x_hp,z_hp,t_h_ms,tilt_deg, x_hp_<p>,z_hp_<p>,t_h_ms_<p> for paper,\n"
      "physics, hybrid, refined, the tilt controller's inputs) plus the command (committed, t11_ms,\n"
      "t_contact_ms, plan_status, Joint-0..5 targets, swing_start_ms). The same decisions as evaluate-dataset\n"
      "on the dataset extract-dataset makes of the log, and as simulate --strike.\n"
      "--params DIR holds regressors.yml, fuzzy.yml, robot.yml, stereo.yml (for --detections) and\n"
      "optionally extract.yml (the extract-dataset config the dataset was made with).\n"
      "Example: spinstrike replay --positions out/sim/positions.csv --params out/params --out out/replay.csv");
  auto* det = sub->add_option("--detections", args->detections, "Detections CSV (frame,t_ms,lu,lv,ru,rv; stereo.yml needed)");
  auto* pos = sub->add_option("--positions", args->positions, "Positions CSV (frame,t_ms,x_cm,y_cm,z_cm)");
  det->excludes(pos);
  sub->add_option("--params", args->params, "Parameter folder")->required();
  sub->add_option("--out", args->out, "Predictions CSV to write")->required();
  AddPredictorOption(*sub, args->predictor);
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    if (args->detections.empty() == args->positions.empty())
      throw CLI::RequiredError("exactly one of --detections or --positions");
    runner = [args]() -> int {
      const std::string cmd = "replay";
      const bool stereo = !args->detections.empty();
      std::set<ParamFileKind> need = {ParamFileKind::kRegressors, ParamFileKind::kFuzzy, ParamFileKind::kRobot};
      if (stereo) need.insert(ParamFileKind::kStereo);
      auto params = LoadParamFolder(args->params, need);
      if (!params) return Fail(cmd, params.error());
      params->runtime.all_predictors = true;
      if (Status s = UsePredictorOption(args->predictor, JoinPath(args->params, "regressors.yml"), &params->runtime); !s)
        return Fail(cmd, s.error());
      auto controller = Controller::Create(params->runtime);
      if (!controller) return Fail(cmd, controller.error());
      auto source = stereo ? OpenDetectionsLog(args->detections, *params->stereo, params->runtime.triangulation)
                           : OpenPositionsLog(args->positions);
      if (!source) return Fail(cmd, source.error());
      Progress progress("replaying", args->common.quiet);
      std::vector<ThrowDecision> decisions;
      auto sum = Replay(**source, **controller, &decisions, [&](long long frames) { progress.Update(frames, 0); });
      progress.Done();
      if (!sum) return Fail(cmd, sum.error());
      if (decisions.empty())
        return Fail(cmd, Error{(*source)->name() + ": no throw reached the feature point (" + sum->BriefReport() + ")"});
      // spin: the controller's final class (every pre-bounce point, extract-dataset's view).
      std::vector<PredictionRow> rows;
      for (const ThrowDecision& d : decisions) rows.push_back({d.throw_id, ToString(d.last.spin), &d});
      if (Status s = WritePredictionsCsv(args->out, rows); !s) return Fail(cmd, s.error());
      if (!args->common.quiet) std::cout << "replay: " << sum->BriefReport() << "\n";
      std::cout << "wrote: " << args->out << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(80, RegisterReplay);

}  // namespace
}  // namespace spinstrike::cli
