// Shared helpers of the fuzzy tests: the default parameter file and temporary files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "spinstrike/fuzzy.hpp"
#include "spinstrike/params.hpp"

namespace spinstrike::test {

inline const std::string kDefaultFuzzy = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/fuzzy-default.yml";

inline std::string TempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_fuzzy_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

inline std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

inline FuzzyParams DefaultParams() {
  auto p = LoadFuzzyParams(kDefaultFuzzy);
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

}  // namespace spinstrike::test
