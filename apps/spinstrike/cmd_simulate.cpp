// spinstrike simulate — the paper's rig in software: launcher, flight, stereo logs, truth.
#include <iostream>
#include <memory>
#include <set>

#include "cli.hpp"
#include "spinstrike/closed_loop.hpp"
#include "spinstrike/render.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/practice.hpp"
#include "spinstrike/report.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike::cli {
namespace {

// The judge's physics: the scenario's ball and table (the truth), the folder's racket.
StrikeModel StrikeModelFor(const ParamFolder& params, const Scenario& scenario) {
  StrikeModel m = params.strike.model;
  m.ball = scenario.ball;
  m.table = scenario.table;
  m.geometry = scenario.geometry;
  return m;
}

void RegisterSimulate(CLI::App& app, Runner& runner) {
  struct Args {
    std::string config, out;
    long long seed = -1;
    int throws = -1;
    std::string render = "none";
    int render_throws = -1;
    double render_noise = RenderOptions{}.noise_sd;
    int render_supersample = RenderOptions{}.ball_supersample;
    int render_motion_samples = RenderOptions{}.motion_samples;
    ChessboardOptions boards;
    std::string params;
    std::string predictor = "refined";
    bool strike = false;
    std::string practice;
    int practice_rounds = 0;
    int eval_throws = 300;
    long long eval_seed = -1;
    double explore_budget = StrikeLearningOptions{}.explore_budget;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Simulate launcher serves, ball flight (drag + Magnus, Nakashima bounce) and the 60 fps stereo rig.\n"
      "Writes into --out: detections.csv, positions.csv, truth.csv (per throw), truth_frames.csv,\n"
      "stereo.yml (the true rig) and summary.md; prints kept/rejected counts per reason.\n"
      "With a free_running_cameras section (configs/free-running-scenario.yml) also camera_detections.csv\n"
      "(camera,t_ms,u,v,r: 2-4 cameras on their own clocks), rig.yml (their true poses, time_offset_ms 0),\n"
      "camera_truth.csv (their true offsets, rates, jitter) and camera_truth_positions.csv (docs/simulator.md).\n"
      "With --render images|video also left/ right/ PNG frames or left.avi right.avi (HuffYUV or FFV1, lossless),\n"
      "frames.csv (frame,t_ms timestamps) and render_truth.csv; with --chessboards N, chessboards/ with\n"
      "N stereo pairs, stereo_calib.xml (image list), stereo.yml and truth.yml (poses, true corners).\n"
      "With --params DIR --strike (closed loop): every kept throw is predicted, the fuzzy tilt and the\n"
      "swing are planned from the folder's fuzzy.yml, robot.yml (and strike.yml), the racket meets the true\n"
      "ball, and --out also gets strikes.csv (one row per throw) and strikes.md (success per launch angle\n"
      "and spin type like the paper's Table 5, with failure reasons), which is printed too.\n"
      "With --practice-rounds N as well, the robot practises: N rounds of --throws serves (default 150; seeds\n"
      "seed+1..seed+N), each struck with the current sets and the practice plan's exploration, logged, and\n"
      "learned from (tune-fuzzy --strikes: outcomes only); after every round the learned sets are judged on\n"
      "--eval-throws other serves (seed --eval-seed); --out gets round-<r>/ folders and practice.md with the\n"
      "success per round (docs/strike-learning.md).\n"
      "Example: spinstrike simulate --config configs/paper-scenario.yml --out out/sim --throws 300 --seed 1");
  sub->add_option("--config", args->config, "Scenario file (YAML, format spinstrike-scenario)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Output folder (created if missing)")->required();
  sub->add_option("--seed", args->seed, "Random seed (overrides the scenario's)")->check(CLI::NonNegativeNumber);
  sub->add_option("--throws", args->throws, "Number of kept throws (overrides the scenario's)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--render", args->render, "Render the ball frames: none (default), images (PNG) or video (AVI)")
      ->check(CLI::IsMember({"none", "images", "video"}));
  sub->add_option("--render-throws", args->render_throws, "Render only the first N throws' frames (default all)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--render-noise", args->render_noise, "Sensor noise sigma in grey levels (default 2)");
  sub->add_option("--render-supersample", args->render_supersample, "Ball anti-aliasing: N x N samples per pixel (default 4)");
  sub->add_option("--render-motion-samples", args->render_motion_samples,
                  "Ball positions averaged over the exposure for motion blur (default 8)");
  sub->add_option("--chessboards", args->boards.pairs, "Render N chessboard stereo pairs into OUT/chessboards/")
      ->check(CLI::Range(0, 999));
  sub->add_option("--board-cols", args->boards.board.cols, "Chessboard inner corners per row (default 9)");
  sub->add_option("--board-rows", args->boards.board.rows, "Chessboard inner corners per column (default 6)");
  sub->add_option("--square-cm", args->boards.board.square_cm, "Chessboard square size in cm (default 4)");
  sub->add_option("--board-blur", args->boards.blur_sd_px, "Chessboard lens blur sigma in px (default 0.8)");
  sub->add_option("--world-square-cm", args->boards.world_square_cm,
                  "Square size of the world board (default: --square-cm)");
  sub->add_flag("--world-board", args->boards.world_board,
                "Also render the board flat on the table at its documented pose (docs/render.md)");
  CLI::Option* params = sub->add_option("--params", args->params,
                                        "Parameter folder (fuzzy.yml, robot.yml, optional strike.yml; docs/strike.md)");
  CLI::Option* strike = sub->add_flag("--strike", args->strike, "Closed loop: strike every kept throw (needs --params)");
  sub->add_option("--predictor", args->predictor,
                  "Closed-loop predictor: refined (default, the best; commits refine.deadline_ms before contact),\n"
                  "hybrid, physics, paper (all need PARAMS/regressors.yml) or truth-error (the stand-in)")
      ->check(CLI::IsMember({"refined", "hybrid", "physics", "paper", "truth-error"}))
      ->capture_default_str();
  CLI::Option* practice = sub->add_option("--practice", args->practice,
                                          "Closed loop as a practice round: practice.yml's tilt offsets (tune-fuzzy --strikes)");
  CLI::Option* rounds_opt = sub->add_option("--practice-rounds", args->practice_rounds,
                                        "Closed loop: practise N rounds from the folder's fuzzy.yml (docs/strike-learning.md)")
                            ->check(CLI::Range(1, 100));
  sub->add_option("--eval-throws", args->eval_throws, "Practice: serves the sets are judged on after every round")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str()
      ->needs(rounds_opt);
  sub->add_option("--eval-seed", args->eval_seed, "Practice: seed of the judgement's serves (default: seed + 1000)")
      ->check(CLI::NonNegativeNumber)
      ->needs(rounds_opt);
  sub->add_option("--explore-budget", args->explore_budget,
                  "Practice: expected returns a round may give up for exploring (share of its strikes)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->needs(rounds_opt);
  strike->needs(params);
  params->needs(strike);
  practice->needs(strike);
  rounds_opt->needs(strike)->excludes(practice);
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      auto scenario = LoadScenario(args->config);
      if (!scenario) return Fail("simulate", scenario.error());
      std::unique_ptr<ClosedLoopStriker> striker;
      if (args->strike) {
        // The real predictors run the robot's controller (regressors.yml needed); truth-error is
        // the stand-in (fuzzy.yml and robot.yml only, strike.yml's error sizes).
        const bool stand_in = args->predictor == "truth-error";
        std::set<ParamFileKind> need = {ParamFileKind::kFuzzy, ParamFileKind::kRobot};
        if (!stand_in) need.insert(ParamFileKind::kRegressors);
        auto folder = LoadParamFolder(args->params, need);
        if (!folder) return Fail("simulate", folder.error());
        const StrikeModel model = StrikeModelFor(*folder, *scenario);
        Result<ClosedLoopStriker> s = Error{""};
        if (stand_in) {
          const std::uint64_t seed = args->seed >= 0 ? static_cast<std::uint64_t>(args->seed) : scenario->seed;
          s = ClosedLoopStriker::CreateTruthPlusError(folder->runtime, model, folder->strike.errors, seed);
        } else {
          if (Status st = UsePredictorOption(args->predictor, JoinPath(args->params, "regressors.yml"), &folder->runtime); !st)
            return Fail("simulate", st.error());
          s = ClosedLoopStriker::Create(folder->runtime, model);
        }
        if (!s) return Fail("simulate", Error{args->params + ": " + s.error().message});
        if (args->practice_rounds > 0) {
          if (args->render != "none" || args->boards.pairs > 0 || args->boards.world_board)
            return Fail("simulate", Error{"--practice-rounds runs the closed loop only (no --render, --chessboards)"});
          PracticeOptions po;
          po.rounds = args->practice_rounds;
          po.round_throws = args->throws > 0 ? args->throws : 150;
          po.eval_throws = args->eval_throws;
          po.seed = args->seed >= 0 ? static_cast<std::uint64_t>(args->seed) : scenario->seed;
          po.eval_seed = args->eval_seed >= 0 ? static_cast<std::uint64_t>(args->eval_seed) : po.seed + 1000;
          po.learning.explore_budget = args->explore_budget;
          po.truth_error = stand_in;
          po.errors = folder->strike.errors;
          po.out_dir = args->out;
          po.command_line = CommandLine();
          const bool quiet = args->common.quiet;
          po.progress = [quiet](const std::string& line) {
            if (!quiet) std::cerr << "simulate: " << line << std::endl;
          };
          auto rounds = RunPracticeRounds(*scenario, folder->runtime, model, po);
          if (!rounds) return Fail("simulate", Error{args->out + ": " + rounds.error().message});
          if (Status st = WritePracticeReport(args->out, *rounds, CommandLine()); !st) return Fail("simulate", st.error());
          std::cout << rounds->BriefReport() << "\n" << rounds->Markdown();
          std::cout << "wrote: " << JoinPath(args->out, "practice.md") << " " << JoinPath(args->out, "practice.png") << " "
                    << JoinPath(args->out, "round-*") << std::endl;
          return kExitOk;
        }
        striker = std::make_unique<ClosedLoopStriker>(std::move(*s));
        if (!args->practice.empty()) {
          auto plan = LoadPracticePlan(args->practice);
          if (!plan) return Fail("simulate", plan.error());
          striker->SetPractice(*plan);
        }
      }
      SimulationOptions opt;
      opt.out_dir = args->out;
      opt.throws = args->throws;
      opt.seed = args->seed;
      opt.command_line = CommandLine();
      const std::uint64_t seed = args->seed >= 0 ? static_cast<std::uint64_t>(args->seed) : scenario->seed;

      // Settings are checked before anything is written.
      LogRenderOptions render;
      render.mode = *RenderModeFromString(args->render);
      render.max_throws = args->render_throws;
      render.options.noise_sd = args->render_noise;
      render.options.ball_supersample = args->render_supersample;
      render.options.motion_samples = args->render_motion_samples;
      render.seed = seed;
      ChessboardOptions boards = args->boards;
      boards.noise_sd = args->render_noise;
      boards.seed = seed;
      if (boards.pairs > 0 || boards.world_board)
        if (Violations v = boards.Validate(); !v.empty()) return Fail("simulate", ViolationError("chessboard settings", v));

      std::vector<std::string> extra_files;
      if (boards.pairs > 0 || boards.world_board) {
        Provenance prov;
        prov.command = opt.command_line;
        prov.inputs.emplace_back(scenario->path, HashFile(scenario->path));
        auto set = WriteChessboardSet(JoinPath(args->out, "chessboards"), *scenario, boards, prov);
        if (!set) return Fail("simulate", set.error());
        if (!args->common.quiet) std::cerr << set->BriefReport() << std::endl;
        extra_files.insert(extra_files.end(), set->files.begin(), set->files.end());
      }

      auto renderer = LogRenderer::Open(args->out, *scenario, render);
      if (!renderer) return Fail("simulate", renderer.error());
      if (render.mode != RenderMode::kNone)
        opt.on_frame = [&renderer](const FrameTruth& ft) { return renderer->OnFrame(ft); };
      Progress progress(render.mode == RenderMode::kNone ? "simulating" : "simulating and rendering",
                        args->common.quiet);
      opt.progress = [&progress](int kept, int wanted) { progress.Update(kept, wanted); };
      if (striker) {
        opt.on_throw = [&striker](const SimulatedThrow& th, const std::vector<WorldPoint>& observed) {
          striker->Strike(th, observed);
          return Status::Ok();
        };
      }
      auto summary = RunSimulation(*scenario, opt);
      progress.Done();
      if (!summary) return Fail("simulate", summary.error());
      auto rendered = renderer->Finish();
      if (!rendered) return Fail("simulate", rendered.error());
      std::cout << summary->FullReport();
      if (render.mode != RenderMode::kNone) std::cout << rendered->BriefReport() << "\n";
      if (striker) {
        const std::string csv = JoinPath(args->out, "strikes.csv"), md = JoinPath(args->out, "strikes.md");
        if (Status st = striker->WriteCsv(csv); !st) return Fail("simulate", st.error());
        report::Markdown doc;
        doc.Heading(1, "Closed-loop strikes");
        doc.Paragraph("Command: `" + CommandLine() + "`. Predictor: " +
                      (args->predictor == "truth-error" ? std::string("truth + error (docs/strike.md)")
                                                        : args->predictor + " (regressors.yml)") +
                      "; parameters from `" + args->params + "`.");
        doc.Paragraph(striker->table().BriefReport());
        std::cout << striker->table().BriefReport() << "\n" << striker->table().Markdown();
        const std::string text = doc.text() + striker->table().Markdown();
        if (Status st = WriteFileAtomically(md, text); !st) return Fail("simulate", st.error());
        summary->files.push_back(csv);
        summary->files.push_back(md);
      }
      std::cout << "wrote:";
      for (const auto& f : summary->files) std::cout << " " << f;
      for (const auto& f : rendered->files) std::cout << " " << f;
      for (const auto& f : extra_files) std::cout << " " << f;
      std::cout << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(10, RegisterSimulate);

}  // namespace
}  // namespace spinstrike::cli
