// Fuzzes the parameter-file loaders (OpenCV FileStorage YAML): scenario and stereo.yml.
#include <opencv2/core/utils/logger.hpp>

#include "fuzz_file.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/sim.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  const std::string path = FuzzFile(data, size, ".yml");
  (void)spinstrike::LoadScenario(path);
  (void)spinstrike::LoadStereoCalibration(path);
  return 0;
}
