// spinstrike tune-detector — the ball detector's config learned from the rig's own footage.
#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "spinstrike/detector_tuning.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike::cli {
namespace {

void RegisterTuneDetector(CLI::App& app, Runner& runner) {
  struct Args {
    std::string left_video, right_video, timestamps, stereo, detector, out, report;
    long long max_frames = 0;
    int min_balls = 20;
    double epipolar_px = 3.0;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "tune-detector",
      "Learn the ball detector's config for a rig from its own stereo footage, with no labels.\n"
      "Each camera's static scene is the median of frames sampled from its footage; the ball is what\n"
      "differs from it, is ball-sized, moves from frame to frame and lies on one epipolar line in both\n"
      "cameras. Its size, blur streaks and colour (orange, white, any) set the detector's keys; the\n"
      "output uses background subtraction (background.model median). extract-dataset --detector reads it.\n"
      "Example: spinstrike tune-detector --left-video left.avi --right-video right.avi --stereo stereo.yml\n"
      "         --out detector.yml --report reports/detector");
  sub->add_option("--left-video", args->left_video, "Left camera: video file or image folder")->required();
  sub->add_option("--right-video", args->right_video, "Right camera: video file or image folder")->required();
  sub->add_option("--timestamps", args->timestamps,
                  "Timestamps CSV frame,t_ms as extract-dataset takes it (checked for its header; tuning does not "
                  "need frame times)");
  sub->add_option("--stereo", args->stereo, "Stereo calibration (stereo.yml): the epipolar check")->required();
  sub->add_option("--detector", args->detector,
                  "Start config (format spinstrike-detector): the keys tuning does not learn (roi, search, tracker) "
                  "come from it; default built-in");
  sub->add_option("--out", args->out, "Learned detector config to write (format spinstrike-detector)")->required();
  sub->add_option("--report", args->report, "Report folder: README.md and tune-detector.png");
  sub->add_option("--max-frames", args->max_frames, "Search only the first N frame pairs (default all)")
      ->check(CLI::Range(0LL, 100000000LL));
  sub->add_option("--min-balls", args->min_balls, "Accepted frame pairs needed (default 20)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--epipolar-px", args->epipolar_px, "Largest |Sampson distance| of a consistent pair (default 3)")
      ->check(CLI::Range(0.1, 100.0));
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      const std::string cmd = "tune-detector";
      auto calib = LoadStereoCalibration(args->stereo);
      if (!calib) return Fail(cmd, calib.error());
      if (!args->timestamps.empty()) {
        auto stamps = CsvReader::Open(args->timestamps, {"frame", "t_ms"});
        if (!stamps) return Fail(cmd, stamps.error());
      }
      DetectorTuningOptions o;
      o.left = args->left_video;
      o.right = args->right_video;
      o.max_frames = args->max_frames;
      o.min_balls = args->min_balls;
      o.epipolar_px = args->epipolar_px;
      if (!args->detector.empty()) {
        auto start = LoadDetectorOptions(args->detector);
        if (!start) return Fail(cmd, start.error());
        o.start = *start;
      }
      Progress progress("searching frames", args->common.quiet);
      o.progress = [&progress](long long done, long long total) { progress.Update(done, total); };
      auto tuning = TuneDetector(o, *calib);
      progress.Done();
      if (!tuning) return Fail(cmd, tuning.error());
      const std::string parent = std::filesystem::path(args->out).parent_path().string();
      if (!parent.empty())
        if (Status st = EnsureDirectory(parent); !st) return Fail(cmd, st.error());
      std::vector<std::string> inputs = {args->stereo};
      if (!args->detector.empty()) inputs.push_back(args->detector);
      const Provenance provenance = MakeProvenance(CommandLine(), inputs);
      if (Status st = SaveDetectorConfig(args->out, tuning->config, &provenance); !st) return Fail(cmd, st.error());
      if (!args->report.empty())
        if (Status st = WriteDetectorTuningReport(args->report, *tuning, o); !st) return Fail(cmd, st.error());
      const DetectorOptions& c = tuning->config;
      std::printf("tune-detector: %lld frame pairs, %d accepted ball pairs; %s ball, radius %.1f-%.1f px, "
                  "background threshold %.0f\nwrote: %s%s%s\n",
                  tuning->frames, tuning->accepted() / 2, tuning->mixed_balls ? "white and coloured" : tuning->neutral_ball ? "white/grey" : "coloured",
                  c.min_radius_px, c.max_radius_px, c.background_threshold, args->out.c_str(),
                  args->report.empty() ? "" : " ", args->report.c_str());
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(35, RegisterTuneDetector);

}  // namespace
}  // namespace spinstrike::cli
