// The valid fixture and the text mutations of the bad-input suite.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bad_input.hpp"
#include "run_spinstrike.hpp"

namespace spinstrike::reliability {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read (fixture)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Spit(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write (fixture)");
}

namespace {

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

std::string JoinCommas(const std::vector<std::string>& f) {
  std::string out;
  for (size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
  return out;
}

size_t ColumnIndex(const std::string& csv, const std::string& column) {
  const auto header = SplitCommas(SplitLines(csv).at(0));
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == column) return i;
  throw std::runtime_error("fixture: no column " + column);
}

void Run(const std::string& args, const std::string& dir) {
  const test::CliResult r = test::RunSpinstrike(args + " --quiet", dir);
  if (r.code != 0) throw std::runtime_error("fixture: spinstrike " + args + " failed: " + r.err);
}

// Builds the fixture into `dir` (complete when dir/done exists).
void Build(const std::string& dir, const std::string& src) {
  fs::remove_all(dir);
  fs::create_directories(dir + "/params");
  Run("simulate --config " + src + "/configs/paper-scenario.yml --out " + dir + "/sim --throws 40 --seed 1", dir);
  Run("extract-dataset --positions " + dir + "/sim/positions.csv --out " + dir + "/dataset.csv", dir);
  Run("fit-regressors --dataset " + dir + "/dataset.csv --out " + dir +
          "/regressors.yml --min-throws 8 --folds 0 --test-fraction 0",
      dir);
  fs::copy_file(dir + "/regressors.yml", dir + "/params/regressors.yml");
  fs::copy_file(src + "/configs/fuzzy-default.yml", dir + "/params/fuzzy.yml");
  fs::copy_file(src + "/configs/robot.yml", dir + "/params/robot.yml");
  fs::copy_file(dir + "/sim/stereo.yml", dir + "/params/stereo.yml");
  // Three of the 88 real flights: fit-physics' valid input stays small.
  Spit(dir + "/throws3.csv", FirstLines(Slurp(src + "/data/real/mpi-launcher/throws.csv"), 4));
  Run("fit-physics --positions " + src + "/data/real/mpi-launcher/positions.csv --throws " + dir +
          "/throws3.csv --every 5 --out " + dir + "/physics.yml",
      dir);
  fs::copy_file(src + "/reports/calibration/rms_per_view.png", dir + "/image.png");
  std::string pgm = "P5\n64 48\n255\n";
  pgm += std::string(64 * 48, '\x80');
  Spit(dir + "/blank.pgm", pgm);
  Spit(dir + "/done", "");
}

}  // namespace

const Fixture& GetFixture() {
  static const Fixture fixture = [] {
    Fixture f;
    f.source = SPINSTRIKE_SOURCE_DIR;
    // ctest runs every case in its own process: the fixture is built once per build of the
    // executable (the stamp holds its mtime) and shared, under a lock for ctest -j.
    f.dir = std::string(SPINSTRIKE_RELIABILITY_DIR) + "/fixture";
    fs::create_directories(SPINSTRIKE_RELIABILITY_DIR);
    const std::string lock_path = std::string(SPINSTRIKE_RELIABILITY_DIR) + "/fixture.lock";
    const int lock = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
    if (lock < 0 || ::flock(lock, LOCK_EX) != 0) throw std::runtime_error(lock_path + ": cannot lock");
    struct stat st {};
    ::stat(SPINSTRIKE_BINARY, &st);
    const std::string stamp = std::to_string(st.st_mtime);
    const std::string stamp_path = f.dir + "/done";
    std::error_code ec;
    bool fresh = fs::exists(stamp_path, ec) && fs::exists(f.dir + "/stamp", ec) && Slurp(f.dir + "/stamp") == stamp;
    if (!fresh) {
      Build(f.dir, f.source);
      Spit(f.dir + "/stamp", stamp);
    }
    ::flock(lock, LOCK_UN);
    ::close(lock);
    return f;
  }();
  return fixture;
}

std::string HeaderOnly(const std::string& csv) { return SplitLines(csv).at(0) + "\n"; }

std::string FirstLines(const std::string& text, int n) {
  auto lines = SplitLines(text);
  lines.resize(std::min(lines.size(), static_cast<size_t>(n)));
  return JoinLines(lines);
}

std::string SetField(const std::string& csv, int line, const std::string& column, const std::string& value) {
  auto lines = SplitLines(csv);
  const size_t c = ColumnIndex(csv, column);
  auto f = SplitCommas(lines.at(static_cast<size_t>(line - 1)));
  f.at(c) = value;
  lines[static_cast<size_t>(line - 1)] = JoinCommas(f);
  return JoinLines(lines);
}

std::string RenameColumn(const std::string& csv, const std::string& from, const std::string& to) {
  auto lines = SplitLines(csv);
  auto f = SplitCommas(lines.at(0));
  f.at(ColumnIndex(csv, from)) = to;
  lines[0] = JoinCommas(f);
  return JoinLines(lines);
}

std::string DropColumn(const std::string& csv, const std::string& column) {
  const size_t c = ColumnIndex(csv, column);
  auto lines = SplitLines(csv);
  for (auto& l : lines) {
    auto f = SplitCommas(l);
    if (c < f.size()) f.erase(f.begin() + static_cast<long>(c));
    l = JoinCommas(f);
  }
  return JoinLines(lines);
}

std::string SwapLines(const std::string& text, int a, int b) {
  auto lines = SplitLines(text);
  std::swap(lines.at(static_cast<size_t>(a - 1)), lines.at(static_cast<size_t>(b - 1)));
  return JoinLines(lines);
}

std::string DuplicateLine(const std::string& text, int line) {
  auto lines = SplitLines(text);
  lines.insert(lines.begin() + line, lines.at(static_cast<size_t>(line - 1)));
  return JoinLines(lines);
}

std::string Truncate(const std::string& text, double fraction) {
  size_t cut = static_cast<size_t>(static_cast<double>(text.size()) * fraction);
  // Move into the middle of a line that is long enough to cut.
  while (cut < text.size() && text[cut] != '\n') ++cut;
  if (cut + 4 >= text.size()) cut = text.size() / 2;
  return text.substr(0, cut + 4);
}

std::string Crlf(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

std::string Replace(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("fixture: '" + from + "' not found");
  std::string out = text;
  out.replace(at, from.size(), to);
  return out;
}

std::string SetYaml(const std::string& yml, const std::string& key, const std::string& value) {
  auto lines = SplitLines(yml);
  for (auto& l : lines) {
    const size_t indent = l.find_first_not_of(' ');
    if (indent == std::string::npos) continue;
    if (l.compare(indent, key.size() + 1, key + ":") == 0) {
      l = l.substr(0, indent) + key + ": " + value;
      return JoinLines(lines);
    }
  }
  throw std::runtime_error("fixture: no YAML key " + key);
}

int FirstMeasuredLine(const std::string& csv, const std::string& column) {
  const auto lines = SplitLines(csv);
  const size_t c = ColumnIndex(csv, column);
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto f = SplitCommas(lines[i]);
    if (c < f.size() && !f[c].empty()) return static_cast<int>(i + 1);
  }
  throw std::runtime_error("fixture: no measured row");
}

}  // namespace spinstrike::reliability
