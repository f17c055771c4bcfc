// spinstrike simulate — the paper's rig in software: launcher, flight, stereo logs, truth.
#include <iostream>

#include "cli.hpp"
#include "spinstrike/sim.hpp"

namespace spinstrike::cli {
namespace {

void RegisterSimulate(CLI::App& app, Runner& runner) {
  struct Args {
    std::string config, out;
    long long seed = -1;
    int throws = -1;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Simulate launcher serves, ball flight (drag + Magnus, Nakashima bounce) and the 60 fps stereo rig.\n"
      "Writes into --out: detections.csv, positions.csv, truth.csv (per throw), truth_frames.csv,\n"
      "stereo.yml (the true rig) and summary.md; prints kept/rejected counts per reason.\n"
      "Example: spinstrike simulate --config configs/paper-scenario.yml --out out/sim --throws 300 --seed 1");
  sub->add_option("--config", args->config, "Scenario file (YAML, format spinstrike-scenario)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Output folder (created if missing)")->required();
  sub->add_option("--seed", args->seed, "Random seed (overrides the scenario's)")->check(CLI::NonNegativeNumber);
  sub->add_option("--throws", args->throws, "Number of kept throws (overrides the scenario's)")
      ->check(CLI::Range(1, 1000000));
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      auto scenario = LoadScenario(args->config);
      if (!scenario) return Fail("simulate", scenario.error());
      SimulationOptions opt;
      opt.out_dir = args->out;
      opt.throws = args->throws;
      opt.seed = args->seed;
      opt.command_line = CommandLine();
      Progress progress("simulating", args->common.quiet);
      opt.progress = [&progress](int kept, int wanted) { progress.Update(kept, wanted); };
      auto summary = RunSimulation(*scenario, opt);
      progress.Done();
      if (!summary) return Fail("simulate", summary.error());
      std::cout << summary->FullReport();
      std::cout << "wrote:";
      for (const auto& f : summary->files) std::cout << " " << f;
      std::cout << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(10, RegisterSimulate);

}  // namespace
}  // namespace spinstrike::cli
