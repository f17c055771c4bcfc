// LoadParamFolder: one parameter folder, every file validated, every problem listed.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "spinstrike/params.hpp"

namespace spinstrike {

const std::vector<ParamFileInfo>& ParamFolderFiles() {
  static const std::vector<ParamFileInfo> files = {
      {ParamFileKind::kStereo, "stereo.yml", "stereo calibration (stereo-calibrate): pixel detections"},
      {ParamFileKind::kRegressors, "regressors.yml", "hitting-plane predictors (fit-regressors)"},
      {ParamFileKind::kFuzzy, "fuzzy.yml", "racket-tilt controllers (tune-fuzzy)"},
      {ParamFileKind::kRobot, "robot.yml", "arm geometry and limits"},
      {ParamFileKind::kExtract, "extract.yml", "the extract-dataset settings the dataset was made with"},
      {ParamFileKind::kStrike, "strike.yml", "racket model and ideal-tilt aim of the strike judge"},
      {ParamFileKind::kRig, "rig.yml", "free-running cameras (import-rig, extract-dataset --rig-out): camera detections"},
      {ParamFileKind::kPractice, "practice.yml",
       "tilt offsets of the next practice round (tune-fuzzy --strikes); used only when asked (simulate --practice)"},
  };
  return files;
}

const char* FileName(ParamFileKind kind) noexcept {
  for (const ParamFileInfo& f : ParamFolderFiles())
    if (f.kind == kind) return f.name;
  return "?";
}

namespace {

std::string KnownList() {
  std::string list;
  for (const ParamFileInfo& f : ParamFolderFiles()) list += (list.empty() ? "" : ", ") + std::string(f.name);
  return list;
}

}  // namespace

Result<ParamFolder> LoadParamFolder(const std::string& dir, const std::set<ParamFileKind>& required) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{dir + ": parameter folder not found"};
  ParamFolder out;
  out.dir = dir;
  std::vector<std::string> problems;

  // Every *.yml / *.yaml must be one of the known files; the required ones must be there.
  std::vector<std::string> unknown;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    if (ext != ".yml" && ext != ".yaml") continue;
    const auto& known = ParamFolderFiles();
    auto it = std::find_if(known.begin(), known.end(), [&](const ParamFileInfo& f) { return name == f.name; });
    if (it == known.end()) unknown.push_back(name);
    else out.present.insert(it->kind);
  }
  if (ec) return Error{dir + ": cannot list the parameter folder: " + ec.message()};
  std::sort(unknown.begin(), unknown.end());
  for (const std::string& u : unknown)
    problems.push_back(JoinPath(dir, u) + ": unknown parameter file (a parameter folder holds " + KnownList() + ")");
  for (ParamFileKind k : required)
    if (!out.Has(k)) problems.push_back(JoinPath(dir, FileName(k)) + ": missing");

  auto path = [&](ParamFileKind k) {
    const std::string p = JoinPath(dir, FileName(k));
    out.files.push_back(p);
    return p;
  };
  RuntimeParams& rt = out.runtime;
  if (out.Has(ParamFileKind::kRegressors)) {
    if (auto r = LoadRegressors(path(ParamFileKind::kRegressors))) {
      rt.regressors = r->regs;
      out.regressors = std::move(*r);
    } else {
      problems.push_back(r.error().message);
    }
  }
  if (out.Has(ParamFileKind::kFuzzy)) {
    if (auto f = LoadFuzzyParams(path(ParamFileKind::kFuzzy))) rt.fuzzy = *f;
    else problems.push_back(f.error().message);
  }
  if (out.Has(ParamFileKind::kRobot)) {
    if (auto r = LoadRobotParams(path(ParamFileKind::kRobot))) rt.robot = *r;
    else problems.push_back(r.error().message);
  }
  if (out.Has(ParamFileKind::kStereo)) {
    const std::string p = path(ParamFileKind::kStereo);
    if (auto s = LoadStereoCalibration(p)) {
      if (auto g = ToStereoGeometry(*s)) rt.stereo = *g;
      else problems.push_back(p + ": " + g.error().message);
      out.stereo = std::move(*s);
    } else {
      problems.push_back(s.error().message);
    }
  }
  if (out.Has(ParamFileKind::kRig)) {
    if (auto r = LoadRig(path(ParamFileKind::kRig))) rt.rig = r->rig;
    else problems.push_back(r.error().message);
  }
  if (out.Has(ParamFileKind::kPractice)) {
    if (auto p = LoadPracticePlan(path(ParamFileKind::kPractice))) out.practice = *p;
    else problems.push_back(p.error().message);
  }
  if (out.Has(ParamFileKind::kStrike)) {
    if (auto s = LoadStrikeParams(path(ParamFileKind::kStrike))) out.strike = *s;
    else problems.push_back(s.error().message);
  }
  // The extraction settings the dataset (and so the regressors) came from.
  ExtractionOptions extract;
  if (out.Has(ParamFileKind::kExtract)) {
    const std::string p = path(ParamFileKind::kExtract);
    if (auto e = LoadExtractionOptions(p)) extract = *e;
    else problems.push_back(e.error().message);
    if (out.Has(ParamFileKind::kRegressors) && std::abs(extract.labels.y_hp_cm - rt.regressors.y_hp_cm) > 1e-6)
      problems.push_back(p + ": labels.y_hp_cm: differs from regressors.yml y_hp_cm (not one hitting plane)");
  }
  UseExtractionOptions(extract, &rt);

  // Cross-checks only when every file loaded (else they would repeat the load errors).
  if (problems.empty()) {
    // Includes stereo.yml's geometry (a triangulator is made from it) and image size.
    const std::vector<std::string> cross =
        out.Has(ParamFileKind::kRegressors) ? rt.Validate() : rt.ValidateTiltAndArm();
    for (const std::string& p : cross) problems.push_back(JoinPath(dir, p));
  }
  if (!problems.empty()) {
    std::string msg = dir + ": " + std::to_string(problems.size()) + " problem(s) in the parameter folder: ";
    for (size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
    return Error{msg};
  }
  return out;
}

}  // namespace spinstrike
