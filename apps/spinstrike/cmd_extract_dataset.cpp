// spinstrike extract-dataset — from a recorded log to the per-throw dataset CSV.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "spinstrike/dataset.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike::cli {
namespace {

// Lines in a file (the progress total), read in chunks; 0 when unreadable.
long long CountLines(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return 0;
  static char buf[1 << 16];
  long long lines = 0;
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
    for (size_t i = 0; i < n; ++i) lines += buf[i] == '\n';
  std::fclose(f);
  return lines;
}

// --camera-detections values: files, and folders standing for their *.csv files (sorted).
Result<std::vector<std::string>> CameraLogPaths(const std::vector<std::string>& given) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& g : given) {
    std::error_code ec;
    if (!fs::is_directory(g, ec)) {
      out.push_back(g);
      continue;
    }
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(g, ec))
      if (e.path().extension() == ".csv") files.push_back(e.path().string());
    if (files.empty()) return Error{g + ": no *.csv camera detection logs in the folder"};
    std::sort(files.begin(), files.end());
    out.insert(out.end(), files.begin(), files.end());
  }
  return out;
}

// --cameras a,b,c: rig indices; an Error names an unknown camera.
Result<std::vector<int>> CameraIndices(const std::string& list, const RigGeometry& rig, const std::string& rig_path) {
  std::vector<int> out;
  if (list.empty()) return out;
  std::stringstream ss(list);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const int i = rig.Find(name);
    if (i < 0) {
      std::string names;
      for (const RigCamera& c : rig.cameras) names += (names.empty() ? "" : ", ") + c.name;
      return Error{"--cameras: '" + name + "' is not a camera of " + rig_path + " (" + names + ")"};
    }
    out.push_back(i);
  }
  if (out.size() < 2) return Error{"--cameras: expected at least two cameras"};
  return out;
}

void RegisterExtractDataset(CLI::App& app, Runner& runner) {
  struct Args {
    std::string detections, positions, left_video, right_video, timestamps, stereo, config, out, report, detector;
    std::vector<std::string> camera_detections;
    std::string rig, rig_out, cameras, clock_offsets = "estimate", positions_out, camera_method = "fit";
    std::string detections_out;
    bool refine_rig = false, leave_one_out = false, refine_intrinsics = false;
    int refine_logs = 6;
    double y_hp = table::kDefaultHittingPlaneYCm;
    double frame_rate = 0.0;
    double exposure_ms = 0.0;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "extract-dataset",
      "Split a log into throws and write one dataset row per throw: spin class (top/back/none against the\n"
      "drag-only model), point-11 features (x2..z2, x11..vz11, az11, az_vy11) and the hitting-plane labels\n"
      "(x_hit, z_hit, t_hit_ms from point 11). Prints found/kept/dropped counts and the spin classes.\n"
      "Example: spinstrike extract-dataset --detections out/sim/detections.csv --stereo out/sim/stereo.yml\n"
      "         --out out/dataset.csv --report reports/extraction\n"
      "Free-running cameras (a continuous-time fit of each throw to every camera's pixels, docs/rig.md):\n"
      "         spinstrike extract-dataset --camera-detections data/real/lfg-launcher/camera-detections\n"
      "         --rig configs/rig-lfg.yml --refine-rig --rig-out out/rig.yml --y-hp 20 --out out/rig-dataset.csv");
  auto* det = sub->add_option("--detections", args->detections, "Detections CSV (frame,t_ms,lu,lv,ru,rv; raw pixels)")
                  ->check(CLI::ExistingFile);
  auto* pos = sub->add_option("--positions", args->positions, "Positions CSV (frame,t_ms,x_cm,y_cm,z_cm; world frame)")
                  ->check(CLI::ExistingFile);
  auto* lv = sub->add_option("--left-video", args->left_video, "Left video file or image folder")->check(CLI::ExistingPath);
  auto* rv = sub->add_option("--right-video", args->right_video, "Right video file or image folder")
                 ->check(CLI::ExistingPath);
  sub->add_option("--timestamps", args->timestamps, "Timestamps CSV (frame,t_ms) for the videos")
      ->check(CLI::ExistingFile);
  sub->add_option("--detector", args->detector, "Ball-detector config for video (format spinstrike-detector; "
                                                 "see configs/detector.yml; default: built-in orange-ball settings)")
      ->check(CLI::ExistingFile);
  sub->add_option("--exposure-ms", args->exposure_ms,
                  "Video: exposure time; timestamps are exposure starts, samples are taken at mid-exposure")
      ->check(CLI::Range(0.0, 1000.0));
  auto* cam = sub->add_option("--camera-detections", args->camera_detections,
                              "Camera detections CSV(s) of N >= 2 free-running cameras (camera,t_ms,u,v; raw\n"
                              "pixels; each file a recording on its own clock) or folders of them; needs --rig")
                  ->check(CLI::ExistingPath);
  sub->add_option("--rig", args->rig, "rig.yml (spinstrike import-rig) or stereo.yml, for --camera-detections")
      ->check(CLI::ExistingFile);
  sub->add_option("--cameras", args->cameras, "Use only these rig cameras (comma-separated names, >= 2)");
  sub->add_option("--camera-method", args->camera_method,
                  "fit: each throw's trajectory fitted to every camera's pixels (offline, best accuracy);\n"
                  "causal: the runtime's causal triangulation (Controller::UpdateCamera) on a grid of\n"
                  "--frame-rate (default 60) points per second, with the rig's clock offsets; replay\n"
                  "--camera-detections decides alike on the dataset it gives")
      ->check(CLI::IsMember({"fit", "causal"}));
  auto* offsets = sub->add_option("--clock-offsets", args->clock_offsets,
                  "estimate: each recording's camera clock offsets from its flights; rig: the rig's")
      ->check(CLI::IsMember({"estimate", "rig"}));
  auto* refine = sub->add_flag("--refine-rig", args->refine_rig,
                "First refine the rig's extrinsics and clock offsets from the flights (a bundle adjustment\n"
                "on up to --refine-logs recordings), then fit every recording with the refined rig");
  auto* intr = sub->add_flag("--refine-intrinsics", args->refine_intrinsics,
                             "With --refine-rig: also each lens's focal length, principal point, k1 and k2\n"
                             "(priors 0.5 %, 5 px, 0.05; docs/rig.md says what it did on the bundled rig)");
  sub->add_option("--refine-logs", args->refine_logs, "Recordings the refinement uses (spread over the list)")
      ->check(CLI::Range(1, 1000));
  auto* rig_out = sub->add_option("--rig-out", args->rig_out, "Write the rig as fitted (refined poses; median clock offsets)");
  auto* loco = sub->add_flag("--leave-one-camera-out", args->leave_one_out,
                "Report: fit without each camera in turn and compare with its own detections (slower)");
  sub->add_option("--positions-out", args->positions_out,
                  "Write the positions log the dataset is extracted from (positions CSV, world frame)");
  sub->add_option("--detections-out", args->detections_out,
                  "Video: write the detector's per-frame ball centres and radii (detections CSV, raw pixels;\n"
                  "t_ms at mid-exposure, so --detections on it gives the same dataset)")
      ->needs(lv);
  det->excludes(pos);
  cam->excludes(det)->excludes(pos);
  lv->excludes(cam);
  lv->excludes(det)->excludes(pos);
  lv->needs(rv);
  rv->needs(lv);
  sub->add_option("--stereo", args->stereo, "stereo.yml (needed for detections and video)")->check(CLI::ExistingFile);
  sub->add_option("--frame-rate", args->frame_rate,
                  "Resample the input to this camera rate (fps): each frame keeps the measured sample\n"
                  "nearest its time, as recorded (e.g. 60 for a 180-380 Hz real log; 0 = as recorded)")
      ->check(CLI::Range(0.0, 10000.0));
  auto* yhp = sub->add_option("--y-hp", args->y_hp, "Hitting plane y in cm (default -42, or the config's)");
  sub->add_option("--config", args->config, "Extraction config (YAML, format spinstrike-extract; "
                                             "see configs/extract-dataset.yml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Dataset CSV to write")->required();
  sub->add_option("--report", args->report, "Folder for extraction.md and its plots");
  AddCommonOptions(*sub, args->common);
  intr->needs(refine);
  sub->callback([args, &runner, yhp, sub, offsets, refine, rig_out, loco, intr] {
    if (args->detections.empty() && args->positions.empty() && args->left_video.empty() &&
        args->camera_detections.empty())
      throw CLI::RequiredError("one of --detections, --positions, --camera-detections or --left-video/--right-video");
    if (!args->camera_detections.empty() && args->rig.empty())
      throw CLI::RequiredError("--rig (needed with --camera-detections)");
    if ((!args->detections.empty() || !args->left_video.empty()) && args->stereo.empty())
      throw CLI::RequiredError("--stereo (needed with --detections or video)");
    const bool y_given = yhp->count() > 0;
    (void)sub;
    if (args->camera_method == "causal") {
      // The causal path has no fit: nothing to estimate, refine or leave out.
      for (const CLI::Option* o : {offsets, refine, rig_out, loco, intr})
        if (o->count() > 0) throw CLI::ValidationError(o->get_name(), "only with --camera-method fit");
    }
    runner = [args, y_given]() -> int {
      const char* cmd = "extract-dataset";
      ExtractionOptions options;
      if (!args->config.empty()) {
        auto loaded = LoadExtractionOptions(args->config);
        if (!loaded) return Fail(cmd, loaded.error());
        options = *loaded;
      }
      if (y_given) options.labels.y_hp_cm = args->y_hp;
      if (Violations v = options.Validate(); !v.empty()) return Fail(cmd, ViolationError("--y-hp/--config", v));
      std::unique_ptr<SampleSource> source;
      std::function<Status()> commit_detections;  // --detections-out, written after the dataset
      std::string input;
      std::optional<RigTracking> tracking;
      std::vector<std::string> log_paths;
      if (!args->camera_detections.empty()) {
        auto rig = LoadRig(args->rig);
        if (!rig) return Fail(cmd, rig.error());
        auto paths = CameraLogPaths(args->camera_detections);
        if (!paths) return Fail(cmd, paths.error());
        auto cams = CameraIndices(args->cameras, rig->rig, args->rig);
        if (!cams) return Fail(cmd, cams.error());
        input = paths->size() == 1 ? paths->front() : args->camera_detections.front();
        log_paths = *paths;
        if (args->camera_method == "causal") {
          // The grid is the frame rate: no resampling afterwards.
          if (args->frame_rate > 0) options.rig_points.point_rate_hz = args->frame_rate;
          args->frame_rate = 0;
          Progress reading("triangulating (causal)", args->common.quiet);
          auto c = TriangulateCameraLogsCausally(log_paths, rig->rig, *cams, options.rig_points,
                                                 [&reading](int done, int total) { reading.Update(done, total); });
          reading.Done();
          if (!c) return Fail(cmd, c.error());
          std::cout << "causal triangulation: " << c->BriefReport() << "\n";
          std::vector<LogSample> samples;
          samples.reserve(c->points.size());
          for (const RigPoint& p : c->points) samples.push_back({0, p.t_ms, p.ok, p.ok ? p.world_cm : Eigen::Vector3d::Zero()});
          source = SamplesFromMemory(input, std::move(samples));
        } else {
          RigTrackingOptions to;
          to.track.cameras = *cams;
          to.track.ball.k_drag_per_m = options.features.model.k_drag_per_m;
          to.estimate_offsets = args->clock_offsets == "estimate";
          to.refine_rig = args->refine_rig;
          to.track.refine_intrinsics = args->refine_intrinsics;
          to.refine_logs = args->refine_logs;
          to.leave_one_camera_out = args->leave_one_out;
          Progress fitting("fitting tracks", args->common.quiet);
          auto t = TrackCameraLogs(log_paths, rig->rig, to,
                                   [&fitting](int done, int total) { fitting.Update(done, total); });
          fitting.Done();
          if (!t) return Fail(cmd, t.error());
          std::vector<LogSample> samples;
          samples.reserve(t->samples.size());
          for (const TrackSample& ts : t->samples) samples.push_back({0, ts.t_ms, true, ts.p_cm});
          source = SamplesFromMemory(input, std::move(samples));
          tracking = std::move(*t);
        }
      } else if (!args->positions.empty()) {
        auto s = OpenPositionsLog(args->positions);
        if (!s) return Fail(cmd, s.error());
        source = std::move(*s);
        input = args->positions;
      } else {
        auto calib = LoadStereoCalibration(args->stereo);
        if (!calib) return Fail(cmd, calib.error());
        if (!args->left_video.empty()) {
          StereoVideoOptions video;
          video.left = args->left_video;
          video.right = args->right_video;
          video.timestamps = args->timestamps;
          video.exposure_ms = args->exposure_ms;
          if (!args->detector.empty()) {
            auto det_config = LoadDetectorOptions(args->detector);
            if (!det_config) return Fail(cmd, det_config.error());
            video.detector = *det_config;
          }
          auto provider = OpenStereoVideo(video);
          if (!provider) return Fail(cmd, provider.error());
          if (!args->detections_out.empty()) {
            const std::string parent = std::filesystem::path(args->detections_out).parent_path().string();
            if (!parent.empty())
              if (Status st = EnsureDirectory(parent); !st) return Fail(cmd, st.error());
            auto tee = TeeDetections(std::move(*provider), args->detections_out);
            if (!tee) return Fail(cmd, tee.error());
            *provider = std::move(tee->provider);
            commit_detections = std::move(tee->commit);
          }
          auto s = TriangulateDetections(args->left_video, std::move(*provider), *calib, options.stereo);
          if (!s) return Fail(cmd, s.error());
          source = std::move(*s);
          input = args->left_video;
        } else {
          auto s = OpenDetectionsLog(args->detections, *calib, options.stereo);
          if (!s) return Fail(cmd, s.error());
          source = std::move(*s);
          input = args->detections;
        }
      }
      PositionsTee* tee = nullptr;
      if (!args->positions_out.empty()) {
        const std::string parent = std::filesystem::path(args->positions_out).parent_path().string();
        if (!parent.empty()) {
          if (Status st = EnsureDirectory(parent); !st) return Fail(cmd, st.error());
        }
        auto t = PositionsTee::Open(std::move(source), args->positions_out);
        if (!t) return Fail(cmd, t.error());
        tee = t->get();
        source = std::move(*t);
      }
      if (args->frame_rate > 0) source = ResampleToFrameRate(std::move(source), args->frame_rate);
      Progress progress("extracting frames", args->common.quiet);
      const std::string counted = args->left_video.empty() ? input : args->timestamps;
      const long long total = !args->common.quiet && ::isatty(2) && !counted.empty() ? CountLines(counted) - 1 : 0;
      auto result = ExtractDataset(*source, options,
                                   [&progress, total](long long frames) { progress.Update(frames, total); });
      progress.Done();
      if (!result) return Fail(cmd, result.error());
      if (Status st = WriteDataset(args->out, result->dataset); !st) return Fail(cmd, st.error());
      if (tee != nullptr) {
        if (Status st = tee->Commit(); !st) return Fail(cmd, st.error());
      }
      if (commit_detections) {
        if (Status st = commit_detections(); !st) return Fail(cmd, st.error());
      }
      if (tracking && !args->rig_out.empty()) {
        RigFile out;
        out.rig = tracking->rig;
        out.notes.push_back("fitted by extract-dataset from " + std::to_string(log_paths.size()) +
                            " camera detection logs over " + args->rig);
        out.notes.push_back(std::string("extrinsics ") + (args->refine_rig ? "refined" : "as given") + ", clock offsets " +
                            (args->clock_offsets == "estimate" ? "the median of the recordings' estimates" : "as given"));
        std::vector<std::string> inputs = {args->rig};
        inputs.insert(inputs.end(), log_paths.begin(), log_paths.end());
        out.provenance = MakeProvenance(CommandLine(), inputs);
        if (Status st = SaveRig(args->rig_out, out); !st) return Fail(cmd, st.error());
      }
      const std::string points_path = DatasetPointsPath(args->out);
      if (Status st = WriteThrowPoints(points_path, result->points); !st) return Fail(cmd, st.error());
      if (!args->report.empty()) {
        if (Status st = WriteExtractionReport(args->report, *result, options, input); !st) return Fail(cmd, st.error());
        if (tracking) {
          if (Status st = WriteTracksReport(args->report, *tracking); !st) return Fail(cmd, st.error());
        }
      }
      if (tracking) std::cout << tracking->FullReport();
      std::cout << result->summary.FullReport();
      std::cout << "wrote: " << args->out << " " << points_path;
      if (!args->positions_out.empty()) std::cout << " " << args->positions_out;
      if (!args->detections_out.empty()) std::cout << " " << args->detections_out;
      if (!args->rig_out.empty() && tracking) std::cout << " " << args->rig_out;
      if (!args->report.empty()) std::cout << " " << JoinPath(args->report, "extraction.md");
      std::cout << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(30, RegisterExtractDataset);

}  // namespace
}  // namespace spinstrike::cli
