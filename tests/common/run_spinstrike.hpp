// Runs the spinstrike executable as a user would (no stdin) and returns its exit code,
// stdout and stderr. For CLI tests; `scratch_dir` holds the captured output files and
// `cwd`, when given, is the working directory of the command; `timeout_s` > 0 kills a run
// that takes longer (exit code 124: a hang is a failure, not a stuck test).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace spinstrike::test {

struct CliResult {
  int code = -1;
  std::string out, err;
};

inline CliResult RunSpinstrike(const std::string& args, const std::string& scratch_dir, const std::string& cwd = "",
                               int timeout_s = 0) {
  const std::string out = scratch_dir + "/stdout", err = scratch_dir + "/stderr";
  const std::string limit = timeout_s > 0 ? "timeout -k 5 " + std::to_string(timeout_s) + " " : std::string();
  const std::string cmd = (cwd.empty() ? std::string() : "cd " + cwd + " && ") + limit +
                          std::string(SPINSTRIKE_BINARY) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace spinstrike::test
