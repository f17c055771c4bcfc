// spinstrike extract-dataset — from a recorded log to the per-throw dataset CSV.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "spinstrike/dataset.hpp"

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

void RegisterExtractDataset(CLI::App& app, Runner& runner) {
  struct Args {
    std::string detections, positions, left_video, right_video, timestamps, stereo, config, out, report, detector;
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
      "         --out out/dataset.csv --report reports/extraction");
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
  det->excludes(pos);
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
  sub->callback([args, &runner, yhp, sub] {
    if (args->detections.empty() && args->positions.empty() && args->left_video.empty())
      throw CLI::RequiredError("one of --detections, --positions or --left-video/--right-video");
    if ((!args->detections.empty() || !args->left_video.empty()) && args->stereo.empty())
      throw CLI::RequiredError("--stereo (needed with --detections or video)");
    const bool y_given = yhp->count() > 0;
    (void)sub;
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
      std::string input;
      if (!args->positions.empty()) {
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
      if (args->frame_rate > 0) source = ResampleToFrameRate(std::move(source), args->frame_rate);
      Progress progress("extracting frames", args->common.quiet);
      const std::string counted = args->left_video.empty() ? input : args->timestamps;
      const long long total = !args->common.quiet && ::isatty(2) && !counted.empty() ? CountLines(counted) - 1 : 0;
      auto result = ExtractDataset(*source, options,
                                   [&progress, total](long long frames) { progress.Update(frames, total); });
      progress.Done();
      if (!result) return Fail(cmd, result.error());
      if (Status st = WriteDataset(args->out, result->dataset); !st) return Fail(cmd, st.error());
      const std::string points_path = DatasetPointsPath(args->out);
      if (Status st = WriteThrowPoints(points_path, result->points); !st) return Fail(cmd, st.error());
      if (!args->report.empty()) {
        if (Status st = WriteExtractionReport(args->report, *result, options, input); !st) return Fail(cmd, st.error());
      }
      std::cout << result->summary.FullReport();
      std::cout << "wrote: " << args->out << " " << points_path;
      if (!args->report.empty()) std::cout << " " << JoinPath(args->report, "extraction.md");
      std::cout << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(30, RegisterExtractDataset);

}  // namespace
}  // namespace spinstrike::cli
