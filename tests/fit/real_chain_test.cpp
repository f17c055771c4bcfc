// The predictors on the bundled real MPI launcher flights through the real commands, as
// scripts/predict-real.sh runs them at 60 Hz: fit-physics, extract-dataset --y-hp 10 on the
// every-3rd-sample log, evaluate-dataset with the paper's config carrying the fitted
// constants and the measured-scatter spin prior; errors against the measured crossings, next to a leave-one-out mean baseline.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../common/run_spinstrike.hpp"
#include "spinstrike/fit.hpp"

namespace {

namespace fs = std::filesystem;
using spinstrike::test::RunSpinstrike;

const std::string kReal = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/mpi-launcher/";

std::string Scratch() {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_realchain_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir.string();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ls(line);
    std::string c;
    for (size_t i = 0; i < head.size(); ++i) {
      if (!std::getline(ls, c, ',')) c.clear();
      row[head[i]] = c;
    }
    rows.push_back(row);
  }
  return rows;
}

TEST(RealFlightsChain, RefinedBeatsTheMeanBaselineAndPhysicsIsSaneAt60Hz) {
  const std::string dir = Scratch();
  // 60 Hz like the paper's cameras: every third sample of the ~180 Hz log.
  {
    std::ifstream in(kReal + "positions.csv");
    std::ofstream out(dir + "/pos60.csv");
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    for (int i = 0; std::getline(in, line); ++i)
      if (i % 3 == 0) out << line << "\n";
  }
  auto r = RunSpinstrike("fit-physics --positions " + dir + "/pos60.csv --throws " + kReal + "throws.csv --out " + dir +
                             "/physics.yml --quiet",
                         dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto phys = spinstrike::LoadPhysics(dir + "/physics.yml");
  ASSERT_TRUE(phys.ok()) << phys.error().message;
  // 60 Hz gives the same constants as the native-rate fit within a few percent.
  EXPECT_NEAR(phys->physics.ball.k_drag_per_m, 0.120, 0.01);
  EXPECT_NEAR(phys->physics.table.restitution, 0.954, 0.02);

  r = RunSpinstrike("extract-dataset --positions " + dir + "/pos60.csv --y-hp 10 --out " + dir + "/ds.csv --quiet", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // The paper's config with this plane, primary physics and the fitted constants.
  std::string regs = Slurp(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-regressors.yml");
  regs.replace(regs.find("y_hp_cm: -42"), 12, "y_hp_cm: 10");
  regs.replace(regs.find("primary: paper"), 14, "primary: physics");
  const std::string pf = Slurp(dir + "/physics.yml");
  const size_t a = pf.find("physics:"), b = pf.find("uncertainty:");
  ASSERT_NE(a, std::string::npos);
  regs += pf.substr(a, b - a);
  // The spin prior from the launcher's measured spin-axis scatter (scripts/predict-real.sh).
  regs +=
      "estimator:\n   position_sd_cm: 0.3\n   kw_prior_sd_per_s: 0.5\n   kw_prior_along_sd_per_s: 0.03\n"
      "   kw_prior_vertical_sd_per_s: 0.03\n   max_iterations: 8\n   step_ms: 4\n";
  std::ofstream(dir + "/regs.yml") << regs;
  // The runtime plans for one hitting plane: the arm's file moved to the same y = 10 cm.
  std::string robot = Slurp(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/robot.yml");
  robot.replace(robot.find("hitting_plane_y_cm: -42"), 23, "hitting_plane_y_cm: 10");
  std::ofstream(dir + "/robot.yml") << robot;
  r = RunSpinstrike("evaluate-dataset --dataset " + dir + "/ds.csv --regressors " + dir + "/regs.yml --robot " + dir +
                        "/robot.yml --predictions " + dir + "/pred.csv --quiet",
                    dir);
  ASSERT_EQ(r.code, 0) << r.err;

  const auto ds = ReadCsv(dir + "/ds.csv");
  const auto pred = ReadCsv(dir + "/pred.csv");
  ASSERT_EQ(ds.size(), pred.size());
  // The no-spin launcher flights are the class that reaches a post-bounce plane (48).
  std::vector<size_t> none;
  for (size_t i = 0; i < ds.size(); ++i)
    if (ds[i].at("spin") == "none") none.push_back(i);
  ASSERT_GE(none.size(), 40u);
  struct Q {
    const char* label;
    const char* col;
  };
  for (const Q q : {Q{"z_hit", "z_hp_"}, Q{"t_hit_ms", "t_h_ms_"}, Q{"x_hit", "x_hp_"}}) {
    double sum = 0;
    for (size_t i : none) sum += std::stod(ds[i].at(q.label));
    double base = 0, phys_e = 0, refined = 0;
    for (size_t i : none) {
      const double truth = std::stod(ds[i].at(q.label));
      base += std::abs((sum - truth) / static_cast<double>(none.size() - 1) - truth);
      phys_e += std::abs(std::stod(pred[i].at(std::string(q.col) + "physics")) - truth);
      refined += std::abs(std::stod(pred[i].at(std::string(q.col) + "refined")) - truth);
    }
    const double n = static_cast<double>(none.size());
    base /= n, phys_e /= n, refined /= n;
    SCOPED_TRACE(q.label);
    // Measured (docs/predict.md): baseline z 0.90 cm, T 24 ms, x 2.5 cm; refined 0.22 / 0.84 / 0.11.
    EXPECT_LT(refined, 0.4 * base) << "refined " << refined << " baseline " << base;
    // Physics at point 11 is 1.9 cm / 30 ms / 2.2 cm: z and T_h worse than the baseline on
    // these very repeatable serves (docs/predict.md); a broken model (units, no bounce, the
    // isotropic spin prior's sideways kicks: x 4.9 cm) is far off.
    EXPECT_LT(phys_e, 3.0 * base + 1.0) << "physics " << phys_e << " baseline " << base;
    if (std::string(q.label) == "x_hit") {
      EXPECT_LT(phys_e, 1.2 * base) << "physics " << phys_e << " baseline " << base;
    }
  }
}

}  // namespace
