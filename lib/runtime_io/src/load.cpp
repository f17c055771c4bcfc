// LoadParams: one parameter folder, every file validated, every problem listed.
#include <filesystem>

#include "spinstrike/fit.hpp"
#include "spinstrike/runtime_io.hpp"

namespace spinstrike {

Result<ParamSet> LoadParams(const std::string& dir, bool need_stereo) {
  ParamSet set;
  std::vector<std::string> problems;
  auto path = [&](const char* name) { return JoinPath(dir, name); };
  auto exists = [](const std::string& p) { return std::filesystem::is_regular_file(p); };
  if (!std::filesystem::is_directory(dir)) return Error{dir + ": parameter folder not found"};

  const std::string regs_path = path("regressors.yml");
  if (auto r = LoadRegressors(regs_path)) set.runtime.regressors = r->regs;
  else problems.push_back(r.error().message);
  const std::string fuzzy_path = path("fuzzy.yml");
  if (auto f = LoadFuzzyParams(fuzzy_path)) set.runtime.fuzzy = *f;
  else problems.push_back(f.error().message);
  const std::string robot_path = path("robot.yml");
  if (auto r = LoadRobotParams(robot_path)) set.runtime.robot = *r;
  else problems.push_back(r.error().message);
  set.files = {regs_path, fuzzy_path, robot_path};

  const std::string stereo_path = path("stereo.yml");
  if (need_stereo || exists(stereo_path)) {
    set.files.push_back(stereo_path);
    if (auto s = LoadStereoCalibration(stereo_path)) {
      set.stereo = *s;
      set.has_stereo = true;
      if (auto g = ToStereoGeometry(*s)) set.runtime.stereo = *g;
      else problems.push_back(stereo_path + ": " + g.error().message);
    } else {
      problems.push_back(s.error().message);
    }
  }

  // The extraction settings the dataset (and so the regressors) came from.
  const std::string extract_path = path("extract.yml");
  ExtractionOptions extract;
  if (exists(extract_path)) {
    set.files.push_back(extract_path);
    if (auto e = LoadExtractionOptions(extract_path)) extract = *e;
    else problems.push_back(e.error().message);
  }
  extract.spin.model = extract.features.model;  // as ExtractDataset does
  set.runtime.features = extract.features;
  set.runtime.spin = extract.spin;
  const SegmentationOptions& sg = extract.segmentation;
  set.runtime.tracker = sg;  // the segmentation rules, bounce height included
  set.runtime.triangulation = extract.stereo;
  if (exists(extract_path) && std::abs(extract.labels.y_hp_cm - set.runtime.regressors.y_hp_cm) > 1e-6)
    problems.push_back(extract_path + ": labels.y_hp_cm: differs from regressors.yml y_hp_cm (not one hitting plane)");

  // Cross-checks only when every file loaded (else they would repeat the load errors).
  if (problems.empty()) {
    // Includes stereo.yml's geometry (a triangulator is made from it) and image size.
    for (const std::string& p : set.runtime.Validate()) problems.push_back(dir + "/" + p);
  }
  if (!problems.empty()) {
    std::string msg = dir + ": " + std::to_string(problems.size()) + " problem(s) in the parameter folder: ";
    for (size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
    return Error{msg};
  }
  return set;
}

}  // namespace spinstrike
