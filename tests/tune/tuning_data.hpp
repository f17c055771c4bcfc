// Simulated training data for the tuning tests: the paper scenario run through the
// simulator, a dataset CSV written from its truth (what a perfect extraction would give,
// plus |a_z/v_y| noise of the size PHYSICS.md expects) and the simulator's truth.csv.
// (tests/fixtures/sim_dataset builds the predictors' datasets from measured points.)
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "spinstrike/io.hpp"
#include "spinstrike/kinematics.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/closed_loop.hpp"
#include "spinstrike/strike.hpp"
#include "../strike/test_util.hpp"  // kSource, TempPath, PaperScenario, Robot, ModelFor

namespace spinstrike::test {

struct SimulatedData {
  std::string dir, dataset_csv, truth_csv;
  std::vector<SimulatedThrow> throws;
  std::vector<std::vector<WorldPoint>> observed;
};

// Runs `throws` serves and writes dir/dataset.csv next to the simulator's dir/truth.csv.
inline SimulatedData SimulateDataset(const std::string& name, int throws, long long seed, double spin_sd = 0.10) {
  SimulatedData d;
  d.dir = TempPath(name);
  const Scenario sc = PaperScenario();
  SimulationOptions opt;
  opt.out_dir = d.dir;
  opt.throws = throws;
  opt.seed = seed;
  opt.on_throw = [&d](const SimulatedThrow& th, const std::vector<WorldPoint>& pts) {
    d.throws.push_back(th);
    d.observed.push_back(pts);
    return Status::Ok();
  };
  auto run = RunSimulation(sc, opt);
  if (!run) throw std::runtime_error(run.error().message);
  Dataset ds;
  Rng rng(static_cast<std::uint64_t>(seed) + 99);
  for (size_t i = 0; i < d.throws.size(); ++i) {
    const SimulatedThrow& th = d.throws[i];
    const double t11 = Point11TimeMs(d.observed[i]);
    const double noise = rng.Normal();
    if (!std::isfinite(t11)) continue;
    const BallState s = th.path.StateAt(MsToS(t11));
    const BallState s2 = th.path.StateAt(MsToS(d.observed[i][1].t_ms));
    const double az = MToCm(sc.ball.k_magnus_per_rad * s.w_radps.cross(s.v_mps).z());
    const double vy = MToCm(s.v_mps.y());
    const double az_vy = az / vy + (az / vy > 0 ? 1.0 : -1.0) * spin_sd * noise;
    DatasetRow r;
    r.throw_id = th.index;
    r.spin = ToString(th.spin);
    r.n_points = static_cast<int>(d.observed[i].size());
    r.t11_ms = t11;
    r.x2 = MToCm(s2.p_m.x()), r.y2 = MToCm(s2.p_m.y()), r.z2 = MToCm(s2.p_m.z());
    r.x11 = MToCm(s.p_m.x()), r.y11 = MToCm(s.p_m.y()), r.z11 = MToCm(s.p_m.z());
    r.vx11 = MToCm(s.v_mps.x()), r.vy11 = vy, r.vz11 = MToCm(s.v_mps.z());
    r.az11 = az_vy * vy;
    r.az_vy11 = az_vy;
    r.x_hit = MToCm(th.plane()->before.p_m.x());
    r.z_hit = MToCm(th.plane()->before.p_m.z());
    r.t_hit_ms = SToMs(th.plane()->t_s) - t11;
    ds.rows.push_back(r);
  }
  d.dataset_csv = d.dir + "/dataset.csv";
  d.truth_csv = d.dir + "/truth.csv";
  if (Status st = WriteDataset(d.dataset_csv, ds); !st) throw std::runtime_error(st.error().message);
  return d;
}

inline FuzzyParams DefaultFuzzy() {
  auto p = LoadFuzzyParams(kSource + "/configs/fuzzy-default.yml");
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}


}  // namespace spinstrike::test
