// spinstrike fit-physics — k_D, k_M, e and mu from logged flights (positions log).
#include <ctime>
#include <iostream>

#include "cli.hpp"
#include "spinstrike/fit.hpp"

namespace spinstrike::cli {
namespace {

void RegisterFitPhysics(CLI::App& app, Runner& runner) {
  struct Args {
    std::string positions, throws, out, report;
    double gap_ms = 150.0, huber_cm = 1.0, max_flight_ms = 1200.0;
    int every = 1;
    int axis_noise = 0;
    CommonOptions common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "fit-physics",
      "Estimate the drag k_D, Magnus k_M, table restitution e and friction mu from logged ball flights:\n"
      "every flight's initial state and spin and the four constants (Ceres, Huber loss)\n"
      "through drag + Magnus flight and the Nakashima bounce. Flights are split at time gaps, or taken\n"
      "from --throws (throw,spin,t_first_ms, and t_last_ms or n_points). Each flight is fitted alone, then\n"
      "all jointly, then each with its own constants (ball-to-ball spread in the report). Writes physics.yml\n"
      "(format spinstrike-physics v1) for fit-regressors --physics, and prints the constants with their standard errors.\n"
      "Example: spinstrike fit-physics --positions data/real/mpi-launcher/positions.csv\n"
      "         --throws data/real/mpi-launcher/throws.csv --out out/physics-real.yml");
  sub->add_option("--positions", args->positions, "Positions log CSV (frame,t_ms,x_cm,y_cm,z_cm)")->required();
  sub->add_option("--throws", args->throws, "Optional flights table (throw,spin,t_first_ms and t_last_ms or n_points)");
  sub->add_option("--out", args->out, "physics.yml to write")->required();
  sub->add_option("--report", args->report, "Folder for the report (Markdown)");
  sub->add_option("--gap-ms", args->gap_ms, "A time gap longer than this starts a new flight")->check(CLI::Range(1.0, 1e6));
  sub->add_option("--huber-cm", args->huber_cm, "Scale of the robust loss (cm)")->check(CLI::Range(0.01, 100.0));
  sub->add_option("--max-flight-ms", args->max_flight_ms, "Use points up to this long after a flight's start")
      ->check(CLI::Range(101.0, 1e5));
  sub->add_option("--every", args->every, "Use every N-th point (speed; 1 = all)")->check(CLI::Range(1, 100));
  sub->add_option("--axis-noise", args->axis_noise,
                  "Also estimate how much of the spin-axis tilts' spread is measurement noise: N noise\n"
                  "draws of every top/back flight rebuilt on the nominal axis, refitted (0 = off; the\n"
                  "time taken is printed); in the report's \"Spin axes\" section")
      ->check(CLI::Range(0, 1000));
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] {
    runner = [args]() -> int {
      const std::string cmd = "fit-physics";
      auto flights = ReadFlights(args->positions, args->throws, args->gap_ms);
      if (!flights) return Fail(cmd, flights.error());
      if (args->every > 1)
        for (auto& f : *flights) {
          std::vector<WorldPoint> kept;
          for (size_t i = 0; i < f.points.size(); i += static_cast<size_t>(args->every)) kept.push_back(f.points[i]);
          f.points = kept;
        }
      PhysicsFitOptions o;
      o.initial.ball.k_drag_per_m = 0.14;
      o.initial.ball.k_magnus_per_rad = 0.002;
      o.initial.table.restitution = 0.9;
      o.initial.table.friction = 0.25;
      o.huber_cm = args->huber_cm;
      o.max_flight_ms = args->max_flight_ms;
      Progress progress("fitting " + std::to_string(flights->size()) + " flights", args->common.quiet);
      const std::clock_t fit_start = std::clock();
      auto summary = FitPhysics(*flights, o);
      const double fit_cpu_s = static_cast<double>(std::clock() - fit_start) / CLOCKS_PER_SEC;
      double bootstrap_cpu_s = 0.0;
      progress.Done();
      // The fit's errors concern the flights of the log (or the options): name the log.
      if (!summary) return Fail(cmd, Error{args->positions + ": " + summary.error().message});
      if (args->axis_noise > 0) {
        Progress noise_progress("spin-axis bootstrap, " + std::to_string(args->axis_noise) + " draws",
                                args->common.quiet);
        const std::clock_t start = std::clock();
        auto noise = EstimateSpinAxisNoise(*flights, *summary, o, args->axis_noise, 1);
        noise_progress.Done();
        if (!noise) return Fail(cmd, Error{args->positions + ": " + noise.error().message});
        bootstrap_cpu_s = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
        summary->axis_noise = std::move(*noise);
      }
      summary->result.provenance =
          MakeProvenance(CommandLine(), args->throws.empty() ? std::vector<std::string>{args->positions}
                                                             : std::vector<std::string>{args->positions, args->throws});
      if (Status s = SavePhysics(args->out, summary->result); !s) return Fail(cmd, s.error());
      if (!args->report.empty())
        if (Status s = WritePhysicsReport(args->report, *summary); !s) return Fail(cmd, s.error());
      std::cout << summary->FullReport() << "CPU: fit " << fit_cpu_s << " s";
      if (args->axis_noise > 0)
        std::cout << ", spin-axis bootstrap (" << args->axis_noise << " draws) " << bootstrap_cpu_s << " s";
      std::cout << "\nwrote: " << args->out << std::endl;
      return kExitOk;
    };
  });
}

const bool kRegistered = AddCommand(45, RegisterFitPhysics);

}  // namespace
}  // namespace spinstrike::cli
