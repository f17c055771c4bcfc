// The bad-input suite: one parameterised case per table row (tables.cpp), every command.
// A rejected input must exit 1 (a path that does not exist too) with one line on
// stderr that names the file and the line or key; it must not crash or hang (60 s limit),
// and the output that existed before the run must be byte for byte unchanged, with no
// temporary file left next to it. An accepted input (code 0, e.g. CRLF line endings) must
// replace the output.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "../common/run_spinstrike.hpp"
#include "bad_input.hpp"

namespace spinstrike::reliability {
namespace {

namespace fs = std::filesystem;

constexpr int kTimeoutS = 60;
const char* const kKnown = "known content: this output existed before the run\n";

const std::vector<Table>& Tables() {
  static const std::vector<Table> tables = AllTables();
  return tables;
}

struct Row {
  size_t table = 0, index = 0;
};

std::vector<Row> RowsOf(const std::string& command) {
  std::vector<Row> rows;
  for (size_t t = 0; t < Tables().size(); ++t)
    if (Tables()[t].command == command)
      for (size_t i = 0; i < Tables()[t].cases.size(); ++i) rows.push_back({t, i});
  return rows;
}

std::string Expand(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [key, value] : vars) {
    for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
      s.replace(at, key.size(), value);
  }
  return s;
}

// Names of the entries of a folder with their contents (files only), for "unchanged".
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> snap;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return snap;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    snap[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? Slurp(e.path().string()) : "<dir>";
  return snap;
}

std::vector<std::string> Leftovers(const std::string& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path().string());
  return found;
}

class BadInput : public ::testing::TestWithParam<Row> {};

TEST_P(BadInput, ExitsWithOneLineNamingFileAndLeavesOutputAlone) {
  const Fixture& fx = GetFixture();
  const Table& table = Tables()[GetParam().table];
  const Case& c = table.cases[GetParam().index];
  const std::string dir = std::string(SPINSTRIKE_RELIABILITY_DIR) + "/cases/" + table.command + "/" + c.name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::map<std::string, std::string> vars = {{"{F}", fx.dir}, {"{C}", dir}, {"{S}", fx.source}};
  vars["{OUT}"] = Expand(table.out, vars);
  vars["{M}"] = std::to_string(FirstMeasuredLine(Slurp(fx.dir + "/sim/positions.csv"), "x_cm"));
  const std::string out = vars["{OUT}"];
  for (const auto& [name, make] : c.files) Spit(dir + "/" + name, make());

  // The output as it was before the run.
  if (table.out_is_folder) {
    fs::create_directories(out);
    Spit(out + "/keep.txt", kKnown);
  } else {
    Spit(out, kKnown);
  }
  const auto before = table.out_is_folder ? Snapshot(out) : std::map<std::string, std::string>{{"", kKnown}};

  const std::string args = Expand(c.args, vars);
  const test::CliResult r = test::RunSpinstrike(args + " --quiet", dir, "", kTimeoutS);
  SCOPED_TRACE("spinstrike " + args + "\nstderr: " + r.err);
  ASSERT_NE(r.code, 124) << "timed out after " << kTimeoutS << " s";
  ASSERT_NE(r.code, -1) << "killed by a signal (crash)";
  ASSERT_LT(r.code, 128) << "killed by a signal (crash)";
  EXPECT_EQ(r.code, c.code);

  const auto after = table.out_is_folder ? Snapshot(out) : std::map<std::string, std::string>{{"", Slurp(out)}};
  if (c.code == 0) {
    EXPECT_NE(after, before) << "an accepted input must write its output";
    return;
  }
  if (c.code == 1) {
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "expected exactly one line on stderr";
    EXPECT_EQ(r.err.rfind("spinstrike " + table.command + ": error: ", 0), 0u);
  }
  for (const auto& e : c.expect) EXPECT_NE(r.err.find(Expand(e, vars)), std::string::npos) << "missing: " << Expand(e, vars);
  EXPECT_TRUE(after == before) << "the existing output was changed by a failed run";
  const std::string parent = table.out_is_folder ? out : fs::path(out).parent_path().string();
  EXPECT_EQ(Leftovers(parent), std::vector<std::string>{}) << "temporary files left behind";
}

std::string RowName(const ::testing::TestParamInfo<Row>& info) {
  return Tables()[info.param.table].cases[info.param.index].name;
}

INSTANTIATE_TEST_SUITE_P(simulate, BadInput, ::testing::ValuesIn(RowsOf("simulate")), RowName);
INSTANTIATE_TEST_SUITE_P(import_rig, BadInput, ::testing::ValuesIn(RowsOf("import-rig")), RowName);
INSTANTIATE_TEST_SUITE_P(stereo_calibrate, BadInput, ::testing::ValuesIn(RowsOf("stereo-calibrate")), RowName);
INSTANTIATE_TEST_SUITE_P(extract_dataset, BadInput, ::testing::ValuesIn(RowsOf("extract-dataset")), RowName);
INSTANTIATE_TEST_SUITE_P(fit_physics, BadInput, ::testing::ValuesIn(RowsOf("fit-physics")), RowName);
INSTANTIATE_TEST_SUITE_P(fit_regressors, BadInput, ::testing::ValuesIn(RowsOf("fit-regressors")), RowName);
INSTANTIATE_TEST_SUITE_P(tune_fuzzy, BadInput, ::testing::ValuesIn(RowsOf("tune-fuzzy")), RowName);
INSTANTIATE_TEST_SUITE_P(evaluate_dataset, BadInput, ::testing::ValuesIn(RowsOf("evaluate-dataset")), RowName);
INSTANTIATE_TEST_SUITE_P(export_fuzzy, BadInput, ::testing::ValuesIn(RowsOf("export-fuzzy")), RowName);
INSTANTIATE_TEST_SUITE_P(replay, BadInput, ::testing::ValuesIn(RowsOf("replay")), RowName);
INSTANTIATE_TEST_SUITE_P(tune_detector, BadInput, ::testing::ValuesIn(RowsOf("tune-detector")), RowName);

// Every command has a table, names are unique, and the counts are printed for the docs.
TEST(BadInputTables, EveryCommandHasItsCasesAndNamesAreUnique) {
  const std::vector<std::string> commands = {"simulate",       "import-rig",       "stereo-calibrate",
                                             "extract-dataset", "fit-physics",      "fit-regressors",
                                             "tune-fuzzy",      "evaluate-dataset", "export-fuzzy",
                                             "replay",         "tune-detector"};
  size_t total = 0;
  for (const auto& cmd : commands) {
    const auto rows = RowsOf(cmd);
    EXPECT_GE(rows.size(), 8u) << cmd;
    std::set<std::string> names;
    for (const Row& r : rows) EXPECT_TRUE(names.insert(Tables()[r.table].cases[r.index].name).second) << cmd;
    std::cout << "bad-input cases: " << cmd << " " << rows.size() << "\n";
    total += rows.size();
  }
  std::cout << "bad-input cases: total " << total << "\n";
  EXPECT_EQ(Tables().size(), commands.size());
}

}  // namespace
}  // namespace spinstrike::reliability
