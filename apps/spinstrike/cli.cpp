#include "cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

namespace spinstrike::cli {
namespace {
std::string g_command_line;

std::vector<std::pair<int, RegisterFn>>& Registry() {
  static std::vector<std::pair<int, RegisterFn>> registry;  // filled during static initialisation
  return registry;
}
}  // namespace

bool AddCommand(int order, RegisterFn fn) {
  Registry().emplace_back(order, fn);
  return true;
}

void RegisterAll(CLI::App& app, Runner& runner) {
  auto list = Registry();
  std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& entry : list) entry.second(app, runner);
}

void AddCommonOptions(CLI::App& sub, CommonOptions& common) {
  sub.add_flag("-q,--quiet", common.quiet, "No progress output on stderr");
}

int Fail(const std::string& command, const Error& error) {
  std::cerr << "spinstrike " << command << ": error: " << error.message << std::endl;
  return kExitBadInput;
}

Progress::Progress(std::string label, bool quiet) : label_(std::move(label)), enabled_(!quiet && isatty(2) != 0) {}

Progress::~Progress() { Done(); }

void Progress::Update(long long done, long long total) {
  if (!enabled_ || total <= 0) return;
  const int percent = static_cast<int>(100 * done / total);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  std::fprintf(stderr, "\r%s %3d%% (%lld/%lld)", label_.c_str(), percent, done, total);
  std::fflush(stderr);
}

void Progress::Done() {
  if (enabled_ && last_percent_ >= 0) std::fprintf(stderr, "\n");
  last_percent_ = -1;
  enabled_ = false;
}

namespace {
// A shell word for one argument: as is when it is plain, else double-quoted (with \ before
// " $ ` \), so a recorded command line can be pasted back into a shell. Double, not single,
// quotes: provenance is written into YAML, where \" is an escape and \' is not.
std::string ShellWord(const std::string& arg) {
  const bool plain = !arg.empty() && arg.find_first_of(" \t\n'\"$`\\!*?;&|<>(){}[]#~") == std::string::npos;
  if (plain) return arg;
  std::string out = "\"";
  for (char c : arg) {
    if (c == '"' || c == '$' || c == '`' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

void SetCommandLine(int argc, char** argv) {
  g_command_line.clear();
  for (int i = 0; i < argc; ++i) {
    if (i) g_command_line += ' ';
    g_command_line += i == 0 ? std::string("spinstrike") : ShellWord(argv[i]);
  }
}

std::string CommandLine() { return g_command_line; }

namespace {

// Where shipped configs may be, in the order searched.
std::vector<std::string> ConfigDirCandidates() {
  namespace fs = std::filesystem;
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SPINSTRIKE_CONFIG_DIR"); env != nullptr && *env != 0) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / "share" / "spinstrike" / "configs").string());
  dirs.emplace_back(SPINSTRIKE_SOURCE_CONFIG_DIR);
  return dirs;
}

}  // namespace

std::string ShippedConfigDir() {
  for (const std::string& d : ConfigDirCandidates())
    if (std::filesystem::is_directory(d)) return d;
  return {};
}

void AddPredictorOption(CLI::App& sub, std::string& predictor) {
  sub.add_option("--predictor", predictor,
                 "What the controller strikes with: refined (default: the point-11 plan of regressors.yml's primary\n"
                 "predictor, refined with every later point until the commit deadline), or one point-11 predictor\n"
                 "committed at the plan: hybrid, physics, paper")
      ->check(CLI::IsMember({"refined", "hybrid", "physics", "paper"}))
      ->capture_default_str();
}

Status UsePredictorOption(const std::string& predictor, const std::string& regressors_path, RuntimeParams* params) {
  StrikePredictor kind = StrikePredictor::kRefined;
  if (!StrikePredictorFromString(predictor, &kind)) return Error{"--predictor: unknown predictor '" + predictor + "'"};
  if (std::string why = UsePredictor(kind, params); !why.empty())
    return Error{regressors_path + ": " + why.substr(why.find(": ") + 2) + " (--predictor " + predictor + ")"};
  return Status::Ok();
}

Status DefaultToShipped(std::string* path, const std::string& name) {
  if (!path->empty()) return Status::Ok();
  auto shipped = ShippedConfig(name);
  if (!shipped) return shipped.error();
  *path = *shipped;
  return Status::Ok();
}

Result<std::string> ShippedConfig(const std::string& name) {
  const std::string dir = ShippedConfigDir();
  if (!dir.empty() && std::filesystem::is_regular_file(std::filesystem::path(dir) / name))
    return (std::filesystem::path(dir) / name).string();
  std::string searched;
  for (const std::string& d : ConfigDirCandidates()) searched += (searched.empty() ? "" : ", ") + d;
  return Error{name + ": shipped config not found (searched " + searched +
               "; set SPINSTRIKE_CONFIG_DIR or pass the file)"};
}

}  // namespace spinstrike::cli
