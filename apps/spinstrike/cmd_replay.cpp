// spinstrike replay — a log through the runtime controller: one strike command per throw.
#include <iostream>
#include <set>

#include "cli.hpp"
#include "spinstrike/evaluate.hpp"

namespace spinstrike::cli {
namespace {

void RegisterReplay(CLI::App& app, Runner& runner) {
  struct Args {
    std::string detections, positions, camera_detections, rig, params, out;
    double frame_rate = 0;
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
      "--params DIR holds regressors.yml, fuzzy.yml, robot.yml, stereo.yml (for --detections), rig.yml (for\n"
      "--camera-detections, unless --rig) and optionally extract.yml (the extract-dataset config the dataset\n"
      "was made with). Camera detections go in one at a time (Controller::UpdateCamera, the causal\n"
      "triangulation of extract-dataset --camera-method causal).\n"
      "Example: spinstrike replay --positions out/sim/positions.csv --params out/params --out out/replay.csv");
  auto* det = sub->add_option("--detections", args->detections, "Detections CSV (frame,t_ms,lu,lv,ru,rv; stereo.yml needed)");
  auto* pos = sub->add_option("--positions", args->positions, "Positions CSV (frame,t_ms,x_cm,y_cm,z_cm)");
  auto* cam = sub->add_option("--camera-detections", args->camera_detections,
                              "Camera detections CSV of free-running cameras (camera,t_ms,u,v; rig.yml needed)");
  sub->add_option("--rig", args->rig, "rig.yml for --camera-detections (default: the parameter folder's)")
      ->check(CLI::ExistingFile);
  sub->add_option("--frame-rate", args->frame_rate,
                  "--camera-detections: points per second of the causal triangulation (default: extract.yml's\n"
                  "rig_points.point_rate_hz, 60)")
      ->check(CLI::Range(0.0, 10000.0));
  det->excludes(pos);
  cam->excludes(det)->excludes(pos);
  sub->add_option("--params", args->params, "Parameter folder")->required();
  sub->add_option("--out", args->out, "Predictions CSV to write")->required();
  AddPredictorOption(*sub, args->predictor);
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    if (args->detections.empty() + args->positions.empty() + args->camera_detections.empty() != 2)
      throw CLI::RequiredError("exactly one of --detections, --positions or --camera-detections");
    runner = [args]() -> int {
      const std::string cmd = "replay";
      const bool stereo = !args->detections.empty();
      std::set<ParamFileKind> need = {ParamFileKind::kRegressors, ParamFileKind::kFuzzy, ParamFileKind::kRobot};
      const bool cameras = !args->camera_detections.empty();
      if (stereo) need.insert(ParamFileKind::kStereo);
      if (cameras && args->rig.empty()) need.insert(ParamFileKind::kRig);
      auto params = LoadParamFolder(args->params, need);
      if (!params) return Fail(cmd, params.error());
      if (cameras && !args->rig.empty()) {
        auto rig = LoadRig(args->rig);
        if (!rig) return Fail(cmd, rig.error());
        params->runtime.rig = rig->rig;
      }
      if (args->frame_rate > 0) params->runtime.rig_triangulation.point_rate_hz = args->frame_rate;
      params->runtime.all_predictors = true;
      if (Status s = UsePredictorOption(args->predictor, JoinPath(args->params, "regressors.yml"), &params->runtime); !s)
        return Fail(cmd, s.error());
      auto controller = Controller::Create(params->runtime);
      if (!controller) return Fail(cmd, controller.error());
      Progress progress("replaying", args->common.quiet);
      std::vector<ThrowDecision> decisions;
      Result<ReplaySummary> sum = Error{""};
      std::string name;
      if (cameras) {
        auto log = ReadCameraLog(args->camera_detections, *params->runtime.rig);
        if (!log) return Fail(cmd, log.error());
        name = log->file;
        sum = ReplayCameraLog(*log, **controller, &decisions, [&](long long n) { progress.Update(n, 0); });
      } else {
        auto source = stereo ? OpenDetectionsLog(args->detections, *params->stereo, params->runtime.triangulation)
                             : OpenPositionsLog(args->positions);
        if (!source) return Fail(cmd, source.error());
        name = (*source)->name();
        sum = Replay(**source, **controller, &decisions, [&](long long frames) { progress.Update(frames, 0); });
      }
      progress.Done();
      if (!sum) return Fail(cmd, sum.error());
      if (decisions.empty())
        return Fail(cmd, Error{name + ": no throw reached the feature point (" + sum->BriefReport() + ")"});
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
