// Fuzzes the parameter-file loaders (OpenCV FileStorage YAML): scenario, stereo.yml and
// rig.yml, a stereo.yml that loads through the triangulation (its geometry checks, the lens
// model's undistortion loop on whatever coefficients the file holds), and import-rig's reader
// of other tools' calibrations (yaml-cpp for what OpenCV's parser rejects).
#include <opencv2/core/utils/logger.hpp>

#include "fuzz_file.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/sim.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/rig_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  const std::string path = FuzzFile(data, size, ".yml");
  (void)spinstrike::LoadScenario(path);
  (void)spinstrike::LoadRig(path);
  (void)spinstrike::ImportCameraCalibration(path, "cam", 100.0);
  (void)spinstrike::ImportCameraCalibration(path + "#2", "cam", 100.0);
  if (auto calib = spinstrike::LoadStereoCalibration(path)) {
    if (auto tri = spinstrike::MakeStereoTriangulator(*calib, spinstrike::TriangulationOptions{})) {
      for (double u : {0.0, 640.0, 1279.0, -1e6, 1e300})
        (void)tri->Triangulate(u, 512.0, u + 10.0, 512.0);
    }
  }
  return 0;
}
