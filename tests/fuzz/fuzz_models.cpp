// Fuzzes the model parameter loaders the runtime is built from: fuzzy.yml, robot.yml and
// regressors.yml (every input is given to all three; each rejects what is not its format).
#include <opencv2/core/utils/logger.hpp>

#include "fuzz_file.hpp"
#include "spinstrike/fit.hpp"
#include "spinstrike/fuzzy.hpp"
#include "spinstrike/kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  const std::string path = FuzzFile(data, size, ".yml");
  (void)spinstrike::LoadFuzzyParams(path);
  (void)spinstrike::LoadRobotParams(path);
  (void)spinstrike::LoadRegressors(path);
  return 0;
}
