// Fuzzes stereo-calibrate's image-list reader (OpenCV XML/YAML imagelist, as OpenCV's
// stereo_calib.xml): any bytes give image pairs or one Error, never a crash or a hang.
#include <opencv2/core/utils/logger.hpp>

#include "fuzz_file.hpp"
#include "spinstrike/calib.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  const std::string path = FuzzFile(data, size, ".xml");
  (void)spinstrike::calib::PairsFromList(path);
  return 0;
}
