// The bad-input suite's machinery: a valid fixture (a small simulated run and every file
// the pipeline derives from it), text mutations that make the broken files users and
// robot logs really produce, and one table row per case (docs/reliability.md).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace spinstrike::reliability {

// The valid inputs, made once per test binary under a temporary folder:
//   sim/ (simulate, 40 throws, seed 1): positions.csv, detections.csv, truth.csv, stereo.yml
//   dataset.csv + dataset_points.csv (extract-dataset --positions)
//   regressors.yml (fit-regressors), params/ (regressors, fuzzy, robot, stereo)
//   image.png (a real PNG, not a chessboard), blank.pgm (a valid image without a board)
struct Fixture {
  std::string dir;     // the fixture folder
  std::string source;  // the source tree (configs/, data/)
};
const Fixture& GetFixture();

// Whole-file helpers.
std::string Slurp(const std::string& path);
void Spit(const std::string& path, const std::string& text);

// Text mutations (line numbers are 1-based, the header is line 1).
std::string HeaderOnly(const std::string& csv);
std::string FirstLines(const std::string& text, int n);
// Sets the field of column `column` on line `line` (CSV).
std::string SetField(const std::string& csv, int line, const std::string& column, const std::string& value);
std::string RenameColumn(const std::string& csv, const std::string& from, const std::string& to);
std::string DropColumn(const std::string& csv, const std::string& column);
std::string SwapLines(const std::string& text, int a, int b);
std::string DuplicateLine(const std::string& text, int line);
// Cuts the text in the middle of a line about `fraction` of the way through.
std::string Truncate(const std::string& text, double fraction = 0.6);
std::string Crlf(const std::string& text);
// Replaces the first occurrence of `from` (which must occur) by `to`.
std::string Replace(const std::string& text, const std::string& from, const std::string& to);
// The line of a YAML file starting with `key:` (after indentation) replaced by `key: value`
// at the same indentation; the first such line.
std::string SetYaml(const std::string& yml, const std::string& key, const std::string& value);
// Sorted positions lines from 2 to n (CSV rows in ascending file order) whose column is
// finite, for picking a measured row.
int FirstMeasuredLine(const std::string& csv, const std::string& column);

// One case. In `args` and file contents, {F} is the fixture folder, {C} the case's own
// folder (fresh per case), {S} the source tree and {OUT} the output path.
struct Case {
  std::string name;  // gtest-friendly: letters, digits and _
  std::string args;
  // Files written into {C} before the run: name -> content made from the fixture.
  std::vector<std::pair<std::string, std::function<std::string()>>> files;
  // Substrings of the one-line error (after placeholder expansion), e.g. the file:line.
  std::vector<std::string> expect;
  int code = 1;  // 0: the input is accepted (documented), 1: bad input, 2: bad usage
};

// A command's table: its output (a file or a folder) and its rows.
struct Table {
  std::string command;
  std::string out;          // "{C}/out.csv" etc.
  bool out_is_folder = false;
  std::vector<Case> cases;
};

std::vector<Table> AllTables();

}  // namespace spinstrike::reliability
