// Shared plumbing of the spinstrike subcommands: registration, exit codes (INTERFACES.md:
// 0 success, 1 bad input, 2 bad usage) and progress output.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "spinstrike/base.hpp"
#include "spinstrike/runtime.hpp"

namespace spinstrike::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitBadUsage = 2;

// Set by the chosen subcommand's callback; main() runs it after parsing.
using Runner = std::function<int()>;

// Options every subcommand has.
struct CommonOptions {
  bool quiet = false;
};
void AddCommonOptions(CLI::App& sub, CommonOptions& common);

// Prints "spinstrike <command>: error: <message>" on stderr and returns kExitBadInput.
int Fail(const std::string& command, const Error& error);

// Progress on stderr: shown only when stderr is a terminal and not --quiet.
class Progress {
 public:
  Progress(std::string label, bool quiet);
  ~Progress();
  void Update(long long done, long long total);
  void Done();

 private:
  std::string label_;
  bool enabled_;
  int last_percent_ = -1;
};

// The folder of the shipped configs (configs/ of the checkout, installed as
// share/spinstrike/configs), found without the working directory: $SPINSTRIKE_CONFIG_DIR
// when set, else share/spinstrike/configs beside the executable's bin/ (an installed
// spinstrike), else the source tree's configs/ the executable was built from. Empty when
// none of them exists.
std::string ShippedConfigDir();
// ShippedConfigDir()/name, or an Error naming the places searched.
Result<std::string> ShippedConfig(const std::string& name);
// Leaves a given *path alone; an empty one becomes ShippedConfig(name).
Status DefaultToShipped(std::string* path, const std::string& name);

// --predictor refined|hybrid|physics|paper: which prediction the controller strikes with
// (spinstrike/runtime.hpp StrikePredictor; the same flag in simulate --strike, replay,
// evaluate-dataset, tune-fuzzy).
void AddPredictorOption(CLI::App& sub, std::string& predictor);
// UsePredictor for the flag's value; an Error names `regressors_path` when it cannot serve it.
Status UsePredictorOption(const std::string& predictor, const std::string& regressors_path, RuntimeParams* params);

// The command line as one string, for provenance.
std::string CommandLine();
void SetCommandLine(int argc, char** argv);

// Subcommand registration. Each cmd_*.cpp defines a Register function and adds it with
//   static const bool kRegistered = cli::AddCommand(30, RegisterExtractDataset);
// `order` sets the position in --help (pipeline order: simulate 10, import-rig 15,
// stereo-calibrate 20, extract-dataset 30, fit-regressors 40, tune-fuzzy 50,
// evaluate-dataset 60, export-fuzzy 70, replay 80).
using RegisterFn = void (*)(CLI::App& app, Runner& runner);
bool AddCommand(int order, RegisterFn fn);
// Calls every registered function in order.
void RegisterAll(CLI::App& app, Runner& runner);

}  // namespace spinstrike::cli
