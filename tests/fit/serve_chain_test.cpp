// The whole chain on served balls (configs/serve-scenario.yml: first bounce on the launcher's
// half, then one or more on the robot's; plane 20 cm inside the end line) through the real
// commands: simulate, extract-dataset, fit-regressors, evaluate-dataset --truth. The
// refinement follows every bounce, so it reaches the simulated figures it has on balls that
// bounce once; a refinement whose post-bounce fit spans a later bounce is cm off.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../common/run_spinstrike.hpp"

namespace {

namespace fs = std::filesystem;
using spinstrike::test::RunSpinstrike;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The value after `key` on the line of `spin` and `predictor` in the "predictors - exact
// crossing" block of evaluate-dataset --truth's summary (indented by four spaces).
double Figure(const std::string& out, const std::string& spin, const std::string& predictor, const std::string& key) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("    ", 0) != 0) continue;
    std::istringstream ls(line);
    std::string s, p;
    ls >> s >> p;
    if (s != spin || p != predictor) continue;
    for (std::string w; ls >> w;)
      if (w == key) {
        double v = 0;
        ls >> v;
        return v;
      }
  }
  ADD_FAILURE() << "no " << spin << " " << predictor << " " << key << " in:\n" << out;
  return 1e9;
}

TEST(ServeChain, TheRefinedPredictorFollowsServedBallsThroughEveryBounce) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_serve_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string d = dir.string();
  const std::string src = SPINSTRIKE_SOURCE_DIR;
  auto r = RunSpinstrike("simulate --config " + src + "/configs/serve-scenario.yml --throws 240 --seed 3 --out " + d +
                             "/sim --quiet",
                         d);
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunSpinstrike("extract-dataset --positions " + d + "/sim/positions.csv --y-hp 20 --out " + d + "/ds.csv --quiet", d);
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunSpinstrike("fit-regressors --dataset " + d + "/ds.csv --y-hp 20 --min-throws 40 --out " + d + "/regs.yml --quiet", d);
  ASSERT_EQ(r.code, 0) << r.err;
  std::string robot = Slurp(src + "/configs/robot.yml");
  robot.replace(robot.find("hitting_plane_y_cm: -42"), 23, "hitting_plane_y_cm: 20");
  std::ofstream(d + "/robot.yml") << robot;
  r = RunSpinstrike("evaluate-dataset --dataset " + d + "/ds.csv --regressors " + d + "/regs.yml --robot " + d +
                        "/robot.yml --predictions " + d + "/pred.csv --report " + d + "/eval --truth " + d +
                        "/sim --scenario " + src + "/configs/serve-scenario.yml",
                    d);
  ASSERT_EQ(r.code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  // Test throws of the fit's split against the exact crossings (seed 3). Backspin serves are
  // slow (60-220 cm/s at the plane) and bounce up to several times: their T_h is loose.
  // Measured: top 0.27 cm / 2.55 ms / 0.15 cm, back 0.91 cm / 16.5 ms / 0.09 cm with the
  // command final at the last frame at least the swing's lead plus the latency before the
  // crossing (before, at the first frame at most 100 ms before it: top 0.38 / 1.86 / 0.34,
  // back 0.63 / 10.0 / 0.25).
  EXPECT_LT(Figure(r.out, "top", "refined", "z"), 0.6);
  EXPECT_LT(Figure(r.out, "top", "refined", "x"), 0.8);
  EXPECT_LT(Figure(r.out, "top", "refined", "T_h"), 3.2);
  EXPECT_LT(Figure(r.out, "back", "refined", "z"), 1.2);
  EXPECT_LT(Figure(r.out, "back", "refined", "x"), 1.3);
  const std::string report = Slurp(d + "/eval/evaluate-dataset.md");
  EXPECT_NE(report.find("| served |"), std::string::npos) << "the per-pattern table names the served throws";
  fs::remove_all(dir);
}

}  // namespace
