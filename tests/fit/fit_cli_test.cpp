// fit-regressors, evaluate-dataset and fit-physics as a user runs them: outputs, exit codes
// and one-line errors naming the file and key.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sim_dataset.hpp"
#include "../common/run_spinstrike.hpp"
#include "spinstrike/evaluate.hpp"
#include "spinstrike/fit.hpp"

namespace {

namespace fs = std::filesystem;
using spinstrike::ReadFile;

using RunResult = spinstrike::test::CliResult;

std::string Temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("spinstrike_fitcli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

RunResult Spinstrike(const std::string& args) {
  return spinstrike::test::RunSpinstrike(args, std::filesystem::path(Temp("stdout")).parent_path().string());
}

const std::string& Dataset() {
  static const std::string path = [] {
    auto ds = spinstrike::testing::SimulatePaperDataset(SPINSTRIKE_SOURCE_DIR, Temp("sim"), 120, 31);
    EXPECT_TRUE(ds.ok());
    return ds->dataset.path;
  }();
  return path;
}

TEST(FitRegressorsCli, WritesRegressorsAndAReportThenEvaluateWritesPredictions) {
  const std::string regs = Temp("regressors.yml"), pred = Temp("pred.csv"), rep = Temp("report");
  RunResult r = Spinstrike("fit-regressors --dataset " + Dataset() + " --out " + regs + " --report " + rep + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("top.hybrid.z_hp: test mean |error|"), std::string::npos) << r.out;
  auto file = spinstrike::LoadRegressors(regs);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->dataset_hash, spinstrike::HashFile(Dataset()));
  EXPECT_TRUE(fs::exists(rep + "/fit-regressors.md"));
  r = Spinstrike("evaluate-dataset --dataset " + Dataset() + " --regressors " + regs + " --predictions " + pred + " --report " +
          rep + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = *ReadFile(pred);
  EXPECT_EQ(csv.rfind("throw,spin,spin_pred,x_hp,z_hp,t_h_ms,tilt_deg,err_x_cm,err_z_cm,err_t_ms,x_hp_paper", 0), 0u)
      << csv.substr(0, 200);
  EXPECT_NE(csv.find("t_h_ms_refined"), std::string::npos);
  const std::string md = *ReadFile(rep + "/evaluate-dataset.md");
  EXPECT_NE(md.find("Sun et al. 2024"), std::string::npos);
  EXPECT_NE(md.find("Spin classification"), std::string::npos);
  EXPECT_TRUE(fs::exists(rep + "/refine_err_vs_ttc.png"));
  EXPECT_TRUE(fs::exists(rep + "/z_pred_vs_actual.png"));
}

// The physics estimator's noise: measured on the dataset by default (median fit_rms_cm /
// sqrt(3): ~0.93 cm on the bundled real flights at 60 fps), kept when the dataset cannot
// tell (no fit_rms_cm column) or when given; anything else is a usage error.
TEST(FitRegressorsCli, TheEstimatorNoiseIsMeasuredOnTheDatasetUnlessGiven) {
  const std::string real = Temp("lfg.csv");
  RunResult r = Spinstrike("extract-dataset --positions " + std::string(SPINSTRIKE_SOURCE_DIR) +
                           "/data/real/lfg-launcher/positions.csv --frame-rate 60 --y-hp 20 --out " + real + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto ds = spinstrike::ReadDataset(real);
  ASSERT_TRUE(ds.ok()) << ds.error().message;
  std::vector<double> rms;
  for (const auto& row : ds->rows) rms.push_back(ds->Extra(row, "fit_rms_cm"));
  std::nth_element(rms.begin(), rms.begin() + static_cast<long>(rms.size() / 2), rms.end());
  const double expected = rms[rms.size() / 2] / std::sqrt(3.0);
  const std::string regs = Temp("regs_noise.yml"), rep = Temp("report_noise");
  r = Spinstrike("fit-regressors --dataset " + real + " --y-hp 20 --min-throws 20 --no-hybrid --out " + regs +
                 " --report " + rep + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto file = spinstrike::LoadRegressors(regs);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_NEAR(file->regs.estimator.position_sd_cm, expected, 1e-9);
  EXPECT_GT(expected, 0.7);  // real points scatter ~1 cm per axis (the simulator's ~0.4)
  EXPECT_NE(ReadFile(rep + "/fit-regressors.md")->find("measured: median fit_rms_cm"), std::string::npos);
  // A dataset without the column (the test fixture's) keeps the estimator's default.
  r = Spinstrike("fit-regressors --dataset " + Dataset() + " --out " + regs + " --report " + rep + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  file = spinstrike::LoadRegressors(regs);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->regs.estimator.position_sd_cm, spinstrike::EstimatorOptions{}.position_sd_cm);
  EXPECT_NE(ReadFile(rep + "/fit-regressors.md")->find("no fit_rms_cm column"), std::string::npos);
  r = Spinstrike("fit-regressors --dataset " + Dataset() + " --out " + regs + " --position-sd-cm 0.5 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  file = spinstrike::LoadRegressors(regs);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->regs.estimator.position_sd_cm, 0.5);
  r = Spinstrike("fit-regressors --dataset " + Dataset() + " --out " + Temp("never.yml") + " --position-sd-cm fast");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--position-sd-cm"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Temp("never.yml")));
}

// The learned bounce on the real flights: fitted per half from the training throws, reported,
// and measurably closer to the measured outgoing velocity than Nakashima on the test throws;
// --bounce nakashima leaves it out; a bad value is a usage error.
TEST(FitRegressorsCli, LearnsTheRealLaunchersBounceOnTheTrainingThrows) {
  const std::string real = Temp("lfg_bounce.csv");
  RunResult r = Spinstrike("extract-dataset --positions " + std::string(SPINSTRIKE_SOURCE_DIR) +
                           "/data/real/lfg-launcher/positions.csv --frame-rate 60 --y-hp 20 --out " + real + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string regs = Temp("regs_bounce.yml"), rep = Temp("report_bounce");
  r = Spinstrike("fit-regressors --dataset " + real + " --y-hp 20 --min-throws 20 --out " + regs + " --report " + rep);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("bounce: learned"), std::string::npos) << r.out;
  auto file = spinstrike::LoadRegressors(regs);
  ASSERT_TRUE(file.ok()) << file.error().message;
  for (int h = 0; h < spinstrike::kTableHalfCount; ++h) {
    const spinstrike::BounceScores& b = file->bounce_scores[static_cast<size_t>(h)];
    std::printf("%s half: %d train / %d test bounces, test |v after| rms nakashima %.1f -> learned %.1f cm/s, gap %.2f cm\n",
                spinstrike::ToString(static_cast<spinstrike::TableHalf>(h)), b.train_n, b.test_n, b.test_nakashima_cm_s,
                b.test_learned_cm_s, b.contact_gap_cm);
    EXPECT_TRUE(file->regs.learned_bounce[static_cast<size_t>(h)].active);
    EXPECT_GE(b.test_n, 10);
    EXPECT_LT(b.test_learned_cm_s, 0.8 * b.test_nakashima_cm_s);
  }
  EXPECT_NE(ReadFile(rep + "/fit-regressors.md")->find("The table bounce the refinement uses"), std::string::npos);
  r = Spinstrike("fit-regressors --dataset " + real + " --y-hp 20 --min-throws 20 --bounce nakashima --out " + regs +
                 " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  file = spinstrike::LoadRegressors(regs);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_FALSE(file->regs.learned_bounce[0].active || file->regs.learned_bounce[1].active);
  // The opt-in spin prior: fitted on the training throws, reported, in the file.
  r = Spinstrike("fit-regressors --dataset " + real + " --y-hp 20 --min-throws 20 --spin-prior learned --out " + regs +
                 " --report " + rep);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("spin prior: learned from"), std::string::npos) << r.out;
  file = spinstrike::LoadRegressors(regs);
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_TRUE(file->regs.spin_prior.active);
  EXPECT_GE(file->regs.spin_prior.throws, 100);
  EXPECT_GT(file->spin_prior_r2[0], 0.2) << "the launch velocity tells the top/backspin apart";
  EXPECT_NE(ReadFile(rep + "/fit-regressors.md")->find("The spin prior of the physics fit"), std::string::npos);
  r = Spinstrike("fit-regressors --dataset " + real + " --out " + Temp("never_b.yml") + " --spin-prior wheels");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--spin-prior"), std::string::npos) << r.err;
  r = Spinstrike("fit-regressors --dataset " + real + " --out " + Temp("never_b.yml") + " --bounce rubber");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--bounce"), std::string::npos) << r.err;
  r = Spinstrike("fit-regressors --dataset " + real + " --out " + Temp("never_b.yml") + " --min-bounces 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--min-bounces"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Temp("never_b.yml")));
}

TEST(EvaluateDatasetCli, RunsThePapersEquationsFromTheShippedConfig) {
  const std::string pred = Temp("paper_pred.csv");
  const RunResult r = Spinstrike("evaluate-dataset --dataset " + Dataset() + " --regressors " + SPINSTRIKE_SOURCE_DIR +
                          "/configs/paper-regressors.yml --predictions " + pred + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("all throws unseen"), std::string::npos);
}

TEST(EvaluateDatasetCli, WithTheSimulatorsTruthWritesTruthMdAndPrintsItsSummary) {
  const std::string pred = Temp("truth_pred.csv"), rep = Temp("truth_report"), sim = Temp("sim");
  RunResult r = Spinstrike("evaluate-dataset --dataset " + Dataset() + " --regressors " + SPINSTRIKE_SOURCE_DIR +
                           "/configs/paper-regressors.yml --predictions " + pred + " --report " + rep + " --truth " + sim +
                           " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(" dataset throws joined to " + sim + "/truth.csv"), std::string::npos) << r.out;
  // The fixture's labels are the exact crossing.
  EXPECT_NE(r.out.find("labels - exact crossing: mean |error| x 0.000 cm, z 0.000 cm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("x_hp floor at point 11"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(rep + "/truth.md"), std::string::npos) << r.out;
  const std::string md = *ReadFile(rep + "/truth.md");
  EXPECT_NE(md.find("| exact (check) |"), std::string::npos) << md;
  EXPECT_NE(md.find("configs/paper-scenario.yml"), std::string::npos);  // the shipped scenario by default
  // A truth folder that is not there: one line naming it, no predictions.
  const std::string never = Temp("never_truth.csv");
  r = Spinstrike("evaluate-dataset --dataset " + Dataset() + " --regressors " + SPINSTRIKE_SOURCE_DIR +
                 "/configs/paper-regressors.yml --predictions " + never + " --truth " + Temp("nosim"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(Temp("nosim")), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(never));
}

TEST(FitRegressorsCli, BadInputsExitOneWithALineNamingFileAndField) {
  // NaN feature in the dataset.
  std::string text = *ReadFile(Dataset());
  const size_t line2 = text.find('\n') + 1;
  std::string row = text.substr(line2, text.find('\n', line2) - line2);
  std::vector<std::string> fields;
  size_t start = 0;
  for (size_t c; (c = row.find(',', start)) != std::string::npos; start = c + 1) fields.push_back(row.substr(start, c - start));
  const std::string nan_ds = Temp("nan.csv");
  std::string bad_row;
  for (size_t i = 0; i < fields.size(); ++i) bad_row += (i == 9 ? std::string("nan") : fields[i]) + ",";
  bad_row += row.substr(start);
  std::string bad = text;
  bad.replace(line2, row.size(), bad_row);
  ASSERT_TRUE(spinstrike::WriteFileAtomically(nan_ds, bad).ok());
  RunResult r = Spinstrike("fit-regressors --dataset " + nan_ds + " --out " + Temp("never.yml") + " --no-hybrid");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(nan_ds + ":2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("z11"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Temp("never.yml")));
  // Unknown feature requested.
  r = Spinstrike("fit-regressors --dataset " + Dataset() + " --out " + Temp("never.yml") + " --features z11,spin_rate");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown dataset feature 'spin_rate'"), std::string::npos) << r.err;
  // Too few throws of a class.
  r = Spinstrike("fit-regressors --dataset " + Dataset() + " --out " + Temp("never.yml") + " --min-throws 500");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("fewer than the 500 needed"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  // A regressors file of another version.
  std::string yml = *ReadFile(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-regressors.yml");
  yml.replace(yml.find("version: 1"), 10, "version: 7");
  const std::string v7 = Temp("v7.yml");
  ASSERT_TRUE(spinstrike::WriteFileAtomically(v7, yml).ok());
  r = Spinstrike("evaluate-dataset --dataset " + Dataset() + " --regressors " + v7 + " --predictions " + Temp("never.csv"));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "spinstrike evaluate-dataset: error: " + v7 +
                       ": key 'version': unsupported version 7 (this build reads 1)\n");
  EXPECT_FALSE(fs::exists(Temp("never.csv")));
  // Missing points file for the hybrid fit.
  const std::string lonely = Temp("lonely.csv");
  ASSERT_TRUE(spinstrike::WriteFileAtomically(lonely, text).ok());
  r = Spinstrike("fit-regressors --dataset " + lonely + " --out " + Temp("never.yml"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("lonely_points.csv"), std::string::npos) << r.err;
}

TEST(FitPhysicsCli, FitsTheSimulatorsConstantsFromItsPositionsLog) {
  // A scenario whose constants are not fit-physics's starting values (PHYSICS.md's, which
  // configs/paper-scenario.yml also uses: a fit that never moved would pass on it).
  std::string scenario = *ReadFile(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
  for (auto [from, to] : {std::pair<std::string, std::string>{"k_drag_per_m: 0.14", "k_drag_per_m: 0.155"},
                          {"k_magnus_per_rad: 0.002", "k_magnus_per_rad: 0.0017"},
                          {"restitution: 0.9\n", "restitution: 0.86\n"},
                          {"friction: 0.25", "friction: 0.2"}}) {
    const size_t at = scenario.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    scenario.replace(at, from.size(), to);
  }
  const std::string config = Temp("shifted-scenario.yml"), sim = Temp("shifted-sim");
  ASSERT_TRUE(spinstrike::WriteFileAtomically(config, scenario).ok());
  RunResult r = Spinstrike("simulate --config " + config + " --out " + sim + " --throws 40 --seed 3 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string out = Temp("physics.yml");
  r = Spinstrike("fit-physics --positions " + sim + "/positions.csv --out " + out + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto f = spinstrike::LoadPhysics(out);
  ASSERT_TRUE(f.ok()) << f.error().message;
  // 40 throws: k_D 0.156, k_M 0.00171, e 0.860, mu 0.197 when this test was written.
  EXPECT_NEAR(f->physics.ball.k_drag_per_m, 0.155, 0.004);
  EXPECT_NEAR(f->physics.ball.k_magnus_per_rad, 0.0017, 0.0001);
  EXPECT_NEAR(f->physics.table.restitution, 0.86, 0.01);
  EXPECT_NEAR(f->physics.table.friction, 0.20, 0.015);
  const RunResult missing = Spinstrike("fit-physics --positions /nonexistent.csv --out " + out);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("/nonexistent.csv"), std::string::npos);
  // A log without a bounce: one line naming the log, nothing written.
  const std::string flat = Temp("flat_positions.csv"), never = Temp("never_flat.yml");
  std::string rows = "frame,t_ms,x_cm,y_cm,z_cm\n";
  for (int i = 0; i < 30; ++i)
    rows += std::to_string(i) + "," + std::to_string(10 * i) + ",0," + std::to_string(300 - 5 * i) + ",40\n";
  ASSERT_TRUE(spinstrike::WriteFileAtomically(flat, rows).ok());
  const RunResult no_bounce = Spinstrike("fit-physics --positions " + flat + " --out " + never + " --quiet");
  EXPECT_EQ(no_bounce.code, 1);
  EXPECT_EQ(no_bounce.err, "spinstrike fit-physics: error: " + flat +
                               ": no usable flight (each needs 6 points before its bounce on the table)\n");
  EXPECT_FALSE(fs::exists(never));
}

TEST(FitPhysicsCli, RealServedFlightsFromATableOfPointCounts) {
  // The lfg recordings' table ends each flight by its number of points (no t_last_ms); its
  // first 14 flights, served ones among them, through every bounce.
  const std::string real = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher/";
  const std::string all = *ReadFile(real + "throws.csv");
  size_t cut = 0;
  for (int lines = 0; lines < 15; ++lines) cut = all.find('\n', cut) + 1;
  const std::string throws = Temp("lfg_throws14.csv"), out = Temp("lfg_physics.yml"), rep = Temp("lfg_physics");
  ASSERT_TRUE(spinstrike::WriteFileAtomically(throws, all.substr(0, cut)).ok());
  const RunResult r = Spinstrike("fit-physics --positions " + real + "positions.csv --throws " + throws + " --out " + out +
                                 " --report " + rep + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto f = spinstrike::LoadPhysics(out);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_GE(f->flights, 13);
  EXPECT_NEAR(f->physics.ball.k_drag_per_m, 0.145, 0.02);  // PHYSICS.md: 0.13-0.16
  EXPECT_LT(f->rms_cm, 2.5);  // the recordings scatter ~1 cm with the odd 5 cm jump
  const std::string md = *ReadFile(rep + "/fit-physics.md");
  EXPECT_NE(md.find("## Ball-to-ball variation"), std::string::npos) << md;
  EXPECT_NE(md.find("| k_D | "), std::string::npos) << md;
  EXPECT_NE(ReadFile(rep + "/spins.csv")->find(",k_drag_per_m,k_magnus_per_rad,restitution,friction,"),
            std::string::npos);
}

TEST(FitPhysicsCli, SpinAxisNoiseOnRealFlightsAndItsErrors) {
  // Seven of the real launcher's flights with the bounce in the log (4 top, 3 back).
  const std::string real = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/mpi-launcher/";
  const std::string all = *ReadFile(real + "throws.csv");
  std::string some = all.substr(0, all.find('\n') + 1);
  for (const char* id : {"\n1,", "\n4,", "\n5,", "\n6,", "\n20,", "\n21,", "\n22,"}) {
    const size_t at = all.find(id);
    ASSERT_NE(at, std::string::npos) << id;
    some += all.substr(at + 1, all.find('\n', at + 1) - at);
  }
  const std::string throws = Temp("throws7.csv"), out = Temp("physics7.yml"), rep = Temp("physics7");
  ASSERT_TRUE(spinstrike::WriteFileAtomically(throws, some).ok());
  RunResult r = Spinstrike("fit-physics --positions " + real + "positions.csv --throws " + throws + " --out " + out +
                           " --report " + rep + " --axis-noise 3 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = *ReadFile(rep + "/fit-physics.md");
  EXPECT_NE(md.find("| spin | flights | with bounce | draws | side noise rms deg"), std::string::npos) << md;
  EXPECT_NE(md.find("| top | 4 | 4 | 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| back | 3 | 3 | 3 |"), std::string::npos) << md;
  EXPECT_NE(ReadFile(rep + "/spins.csv")->find(",res_sd_x_cm,res_sd_y_cm,res_sd_z_cm"), std::string::npos);
  // Without spin labels there is nothing to bootstrap: one line naming the option, no file.
  const std::string never = Temp("never_physics.yml");
  const std::string head = Temp("positions_head7.csv");
  const std::string log = *ReadFile(real + "positions.csv");
  ASSERT_TRUE(spinstrike::WriteFileAtomically(head, log.substr(0, log.find("\n2000,") + 1)).ok());
  r = Spinstrike("fit-physics --positions " + head + " --out " + never + " --axis-noise 2 --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "spinstrike fit-physics: error: " + head +
                       ": --axis-noise: no topspin or backspin flight with a spin axis to bootstrap (label the "
                       "flights with --throws)\n");
  EXPECT_FALSE(fs::exists(never));
}

}  // namespace
