// spinstrike stereo-calibrate — stereo.yml (+ report) from chessboard image pairs.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "spinstrike/calib.hpp"

namespace spinstrike::cli {
namespace {

struct StereoCalibrateArgs {
  std::string left, right, list, out, report;
  int cols = 0, rows = 0;
  double square_cm = 0.0;
  std::string detector = "classic", distortion = "5", loss = "none";
  double robust_scale = 1.0, outlier_k = 5.0, window_factor = 0.3;
  bool keep_outliers = false, no_cross_validation = false;
  int min_pairs = 4, threads = 0;
  std::string world_left, world_right;
  std::vector<double> world_origin{0.0, 0.0};
  double world_yaw_deg = 0.0;
  double world_square_cm = 0.0;  // 0: the calibration board's square size
  CommonOptions common;
};

int Run(const StereoCalibrateArgs& a) {
  const char* kCmd = "stereo-calibrate";
  calib::Board board{a.cols, a.rows, a.square_cm};
  if (Violations v = board.Validate(); !v.empty()) return Fail(kCmd, ViolationError("board", v));
  auto detector = calib::DetectorFromString(a.detector);
  if (!detector) return Fail(kCmd, detector.error());
  auto model = calib::DistortionModelFromString(a.distortion);
  if (!model) return Fail(kCmd, model.error());
  auto loss = calib::RobustLossFromString(a.loss);
  if (!loss) return Fail(kCmd, loss.error());

  auto pairs = a.list.empty() ? calib::PairsFromGlobs(a.left, a.right) : calib::PairsFromList(a.list);
  if (!pairs) return Fail(kCmd, pairs.error());
  const std::string source = a.list.empty() ? a.left + " / " + a.right : a.list;

  calib::DetectionOptions dopt;
  dopt.detector = *detector;
  dopt.window_factor = a.window_factor;
  dopt.threads = a.threads;
  Progress progress("detecting chessboards", a.common.quiet);
  auto detections = calib::DetectBoards(*pairs, board, dopt, [&](int done, int total) { progress.Update(done, total); });
  progress.Done();
  if (!detections) return Fail(kCmd, detections.error());
  int found_any = 0;
  for (const auto& p : detections->pairs) found_any += (p.left.found ? 1 : 0) + (p.right.found ? 1 : 0);
  const std::string board_name = std::to_string(a.cols) + "x" + std::to_string(a.rows);
  if (found_any == 0)
    return Fail(kCmd, Error{source + ": no " + board_name + " chessboard (inner corners) found in any of the " +
                            std::to_string(2 * pairs->size()) + " images (first: " + (*pairs)[0].left + ")"});
  const auto views = calib::UsableViews(*detections);
  if (static_cast<int>(views.size()) < a.min_pairs)
    return Fail(kCmd, Error{source + ": only " + std::to_string(views.size()) + " of " + std::to_string(pairs->size()) +
                            " pairs have the " + board_name + " board in both images; at least " +
                            std::to_string(a.min_pairs) + " are needed (--min-pairs)"});

  calib::CalibrationOptions copt;
  copt.model = *model;
  copt.loss = *loss;
  copt.robust_scale_px = a.robust_scale;
  copt.outlier_k = a.outlier_k;
  copt.keep_outliers = a.keep_outliers;
  copt.min_views = a.min_pairs;
  copt.cross_validate = !a.no_cross_validation;
  copt.threads = a.threads;
  auto summary = calib::CalibrateStereo(views, board, detections->image_size, copt);
  if (!summary) return Fail(kCmd, Error{source + ": " + summary.error().message});
  StereoCalibration& cal = summary->calibration;

  std::string world_note = "no world board given: R_world = identity, t_world_cm = 0 (world = left camera frame)";
  std::vector<std::string> inputs;
  if (!a.list.empty()) inputs.push_back(a.list);
  for (const auto& p : *pairs) inputs.push_back(p.left), inputs.push_back(p.right);
  if (!a.world_left.empty()) {
    calib::Board world_board = board;  // same corner grid; the square size may differ
    if (a.world_square_cm > 0.0) world_board.square_cm = a.world_square_cm;
    calib::BoardDetection det[2];
    const std::string files[2] = {a.world_left, a.world_right};
    for (int k = 0; k < 2; ++k) {
      auto image = calib::ReadGrayImage(files[k]);
      if (!image) return Fail(kCmd, image.error());
      if (image->size() != detections->image_size)
        return Fail(kCmd, Error{files[k] + ": world board image size differs from the calibration images'"});
      det[k] = calib::DetectBoard(*image, world_board, dopt);
      if (!det[k].found) return Fail(kCmd, Error{files[k] + ": no " + board_name + " chessboard found (world board)"});
      inputs.push_back(files[k]);
    }
    calib::WorldBoard placement{a.world_origin[0], a.world_origin[1], a.world_yaw_deg};
    double rms = 0.0;
    if (auto s = calib::SetWorldFrame(cal, world_board, det[0].corners, det[1].corners, placement, &rms); !s)
      return Fail(kCmd, Error{a.world_left + ": " + s.error().message});
    std::ostringstream o;
    o.precision(4);
    o << "board on the table (" << a.world_left << ", " << a.world_right << "), origin corner at (" << placement.origin_x_cm
      << ", " << placement.origin_y_cm << ") cm, yaw " << placement.yaw_deg << " deg; pose fit RMS " << rms << " px";
    world_note = o.str();
  }
  cal.provenance = MakeProvenance(CommandLine(), inputs);
  if (auto s = SaveStereoCalibration(a.out, cal); !s) return Fail(kCmd, s.error());
  if (!a.report.empty()) {
    calib::ReportInputs rin;
    rin.summary = &*summary;
    rin.detections = &*detections;
    rin.world_note = world_note;
    rin.settings = {"inputs: " + source + " (" + std::to_string(pairs->size()) + " pairs)",
                    "board: " + board_name + " inner corners, square " + std::to_string(a.square_cm) + " cm",
                    std::string("detector: ") + a.detector + ", sub-pixel half-window = " +
                        std::to_string(a.window_factor) + " x corner spacing (clamped to 2..15 px)",
                    "distortion model: " + a.distortion + " (every stage), robust loss: " + a.loss +
                        (a.loss != "none" ? " (scale " + std::to_string(a.robust_scale) + " px)" : ""),
                    "outlier k: " + std::to_string(a.outlier_k) + (a.keep_outliers ? ", outliers kept" : ", outliers dropped")};
    if (auto s = calib::WriteCalibrationReport(a.report, rin); !s) return Fail(kCmd, s.error());
  }
  std::cout << summary->FullReport();
  std::cout << "world: " << world_note << "\n";
  std::cout << "wrote: " << a.out;
  if (!a.report.empty()) std::cout << " " << JoinPath(a.report, "calibration.md");
  std::cout << std::endl;
  return kExitOk;
}

void RegisterStereoCalibrate(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<StereoCalibrateArgs>();
  CLI::App* sub = app.add_subcommand(
      "stereo-calibrate",
      "Calibrate a stereo pair from chessboard image pairs: both cameras' intrinsics and distortion, R, T,\n"
      "rectification, uncertainty (covariance + leave-one-out), outlier views, optional world frame.\n"
      "Writes stereo.yml (--out) and with --report DIR calibration.md + plots; prints the RMS (OpenCV's\n"
      "stereo convention), focal lengths with sd's, |T| and the cross-validation spreads.\n"
      "Example: spinstrike stereo-calibrate --list stereo_calib.xml --board-cols 9 --board-rows 6 --square-cm 1\n"
      "         --out stereo.yml --report reports/calib");
  auto* left = sub->add_option("--left", args->left, "Left images: glob (quote it) or folder, paired by sorted order");
  auto* right = sub->add_option("--right", args->right, "Right images: glob or folder");
  auto* list = sub->add_option("--list", args->list, "OpenCV image list (XML/YAML imagelist: left, right, ...)");
  left->needs(right);
  right->needs(left);
  list->excludes(left)->excludes(right);
  sub->add_option("--board-cols", args->cols, "Inner corners per row")->required()->check(CLI::Range(3, 1000));
  sub->add_option("--board-rows", args->rows, "Inner corners per column")->required()->check(CLI::Range(3, 1000));
  sub->add_option("--square-cm", args->square_cm, "Square size in cm (T comes out in these units)")
      ->required()
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", args->out, "stereo.yml to write")->required();
  sub->add_option("--report", args->report, "Report folder (calibration.md + PNG plots)");
  sub->add_option("--detector", args->detector, "Chessboard detector: classic or sb")
      ->check(CLI::IsMember({"classic", "sb"}))
      ->capture_default_str();
  sub->add_option("--distortion", args->distortion, "Distortion model in every stage: 5 (k1 k2 p1 p2 k3) or rational")
      ->check(CLI::IsMember({"5", "rational"}))
      ->capture_default_str();
  sub->add_option("--robust-loss", args->loss, "Robust loss of the joint fit: none, huber, cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str();
  sub->add_option("--robust-scale", args->robust_scale, "Robust loss scale (px)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--outlier-k", args->outlier_k, "Outlier view threshold: median + k * 1.4826 * MAD of view RMS")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--keep-outliers", args->keep_outliers, "Flag outlier views but keep them in the fit");
  sub->add_option("--min-pairs", args->min_pairs, "Usable pairs needed")->check(CLI::Range(3, 100000))->capture_default_str();
  sub->add_option("--window-factor", args->window_factor, "cornerSubPix half-window / corner spacing")
      ->check(CLI::Range(0.05, 0.49))
      ->capture_default_str();
  sub->add_option("--threads", args->threads, "Threads (0: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-cross-validation", args->no_cross_validation, "Skip the leave-one-out refits");
  auto* wl = sub->add_option("--world-left", args->world_left, "Left image of a board lying on the table (world frame)")
                 ->check(CLI::ExistingFile);
  auto* wr = sub->add_option("--world-right", args->world_right, "Right image of the table board")->check(CLI::ExistingFile);
  wl->needs(wr);
  wr->needs(wl);
  sub->add_option("--world-origin-cm", args->world_origin, "World X,Y (cm) of the table board's origin corner")
      ->expected(2)
      ->delimiter(',')
      ->needs(wl);
  sub->add_option("--world-square-cm", args->world_square_cm,
                  "Square size of the table board if it differs from --square-cm (same inner-corner grid)")
      ->check(CLI::PositiveNumber)
      ->needs(wl);
  sub->add_option("--world-yaw-deg", args->world_yaw_deg, "Angle from world +X to the board's +x (cols) axis")->needs(wl);
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    if (args->list.empty() && args->left.empty())
      throw CLI::RequiredError("--left/--right or --list");
    runner = [args]() -> int { return Run(*args); };
  });
}

const bool kRegistered = AddCommand(20, RegisterStereoCalibrate);

}  // namespace
}  // namespace spinstrike::cli
