// Fuzzes the log readers behind extract-dataset and fit-physics: a positions log through
// the whole extraction (segmentation, features, labels), a detections log triangulated
// with the paper rig, and fit-physics' flight reader. Never a crash, a hang or UB.
#include <opencv2/core/utils/logger.hpp>

#include "fuzz_file.hpp"
#include "spinstrike/dataset.hpp"
#include "spinstrike/fit.hpp"
#include "spinstrike/sim.hpp"

namespace {

const spinstrike::StereoCalibration& PaperRig() {
  static const spinstrike::StereoCalibration calib = [] {
    auto s = spinstrike::LoadScenario(std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/paper-scenario.yml");
    if (!s) std::abort();
    return spinstrike::MakeRig(s->rig).ToCalibration();
  }();
  return calib;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  const std::string path = FuzzFile(data, size, ".csv");
  if (auto src = spinstrike::OpenPositionsLog(path)) (void)spinstrike::ExtractDataset(**src, {});
  if (auto src = spinstrike::OpenDetectionsLog(path, PaperRig(), {})) (void)spinstrike::ExtractDataset(**src, {});
  (void)spinstrike::ReadFlights(path, "", 150.0);
  return 0;
}
