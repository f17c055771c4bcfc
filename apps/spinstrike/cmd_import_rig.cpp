// spinstrike import-rig — rig.yml from N >= 2 cameras' calibrations as other tools publish them.
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "cli.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/rig_import.hpp"

namespace spinstrike::cli {
namespace {

struct ImportRigArgs {
  std::vector<std::string> cameras, time_offsets;
  std::string world_from_source, source_unit = "m", out;
  CommonOptions common;
};

// "NAME=VALUE" -> (NAME, VALUE); an Error names the flag.
Result<std::pair<std::string, std::string>> SplitAssignment(const std::string& flag, const std::string& text,
                                                            const std::string& value_name) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    return Error{flag + " '" + text + "': expected NAME=" + value_name};
  return std::pair{text.substr(0, eq), text.substr(eq + 1)};
}

// m, cm, mm, or a positive number of cm per source unit (stereo_calib's square size).
Result<double> SourceUnitCm(const std::string& unit) {
  if (unit == "m") return 100.0;
  if (unit == "cm") return 1.0;
  if (unit == "mm") return 0.1;
  char* end = nullptr;
  const double v = std::strtod(unit.c_str(), &end);
  if (end != unit.c_str() && *end == '\0' && std::isfinite(v) && v > 0) return v;
  return Error{"--source-unit '" + unit + "': expected m, cm, mm or a positive number of cm per source unit"};
}

// "r11 r12 r13 r21 r22 r23 r31 r32 r33 tx ty tz" (spaces or commas): X = R x_src_cm + t_cm.
Result<Eigen::Isometry3d> ParseWorldFromSource(const std::string& text) {
  const std::string flag = "--world-from-source";
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ',') c = ' ';
  std::istringstream in(spaced);
  std::vector<double> v;
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || !std::isfinite(x))
      return Error{flag + ": '" + word + "' is not a finite number (expected \"r11 r12 r13 r21 r22 r23 r31 r32 r33 tx ty tz\")"};
    v.push_back(x);
  }
  if (v.size() != 12)
    return Error{flag + ": expected 12 numbers \"r11 r12 r13 r21 r22 r23 r31 r32 r33 tx ty tz\" (R row by row, t in cm), got " +
                 std::to_string(v.size())};
  Eigen::Matrix3d R;
  R << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  const double orth = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-4)
    return Error{flag + ": R is not a rotation (R R^T differs from I by " + std::to_string(orth) + "; expected < 1e-4)"};
  if (R.determinant() < 0)
    return Error{flag + ": R is a reflection (det -1), expected a rotation (det +1): the cameras' frames and the "
                        "table frame are right-handed, so is the source frame (a sign typo?)"};
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();  // exactly orthonormal
  T.translation() = Eigen::Vector3d(v[9], v[10], v[11]);
  return T;
}

std::string Number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Numbers(const Eigen::Isometry3d& T) {
  std::ostringstream o;
  o.precision(10);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) o << T.linear()(i, j) << ' ';
  o << T.translation().x() << ' ' << T.translation().y() << ' ' << T.translation().z();
  return o.str();
}

int Run(const ImportRigArgs& a) {
  const char* kCmd = "import-rig";
  if (a.cameras.size() < 2)
    return Fail(kCmd, Error{"--camera: expected at least 2 cameras (--camera NAME=FILE, repeated), got " +
                            std::to_string(a.cameras.size())});
  std::vector<std::pair<std::string, std::string>> specs;
  for (const std::string& c : a.cameras) {
    auto kv = SplitAssignment("--camera", c, "FILE");
    if (!kv) return Fail(kCmd, kv.error());
    for (const auto& [name, spec] : specs)
      if (name == kv->first) return Fail(kCmd, Error{"--camera: the name '" + name + "' is given twice"});
    specs.push_back(*kv);
  }
  auto unit_cm = SourceUnitCm(a.source_unit);
  if (!unit_cm) return Fail(kCmd, unit_cm.error());
  Eigen::Isometry3d world_from_source = Eigen::Isometry3d::Identity();
  if (!a.world_from_source.empty()) {
    auto t = ParseWorldFromSource(a.world_from_source);
    if (!t) return Fail(kCmd, t.error());
    world_from_source = *t;
  }
  std::map<std::string, double> offsets;
  for (const std::string& o : a.time_offsets) {
    auto kv = SplitAssignment("--time-offset", o, "MS");
    if (!kv) return Fail(kCmd, kv.error());
    bool known = false;
    for (const auto& s : specs) known = known || s.first == kv->first;
    if (!known) return Fail(kCmd, Error{"--time-offset " + o + ": no --camera is called '" + kv->first + "'"});
    if (offsets.count(kv->first)) return Fail(kCmd, Error{"--time-offset: '" + kv->first + "' is given twice"});
    char* end = nullptr;
    const double ms = std::strtod(kv->second.c_str(), &end);
    if (end == kv->second.c_str() || *end != '\0' || !std::isfinite(ms))
      return Fail(kCmd, Error{"--time-offset " + o + ": '" + kv->second + "' is not a finite number of ms"});
    offsets[kv->first] = ms;
  }

  // Every camera's problems in one line.
  RigFile file;
  std::vector<ImportedCamera> imported;
  std::string problems;
  std::vector<std::string> inputs;
  for (const auto& [name, spec] : specs) {
    auto cam = ImportCameraCalibration(spec, name, *unit_cm);
    if (!cam) {
      problems += (problems.empty() ? "" : "; ") + cam.error().message;
      continue;
    }
    imported.push_back(*cam);
    const std::string files = spec.substr(0, spec.rfind('#'));
    for (size_t start = 0;;) {
      const size_t comma = files.find(',', start);
      inputs.push_back(files.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (!problems.empty()) return Fail(kCmd, Error{problems});
  for (ImportedCamera& c : imported) {
    if (auto it = offsets.find(c.camera.name); it != offsets.end()) c.camera.time_offset_ms = it->second;
    file.rig.cameras.push_back(c.camera);
  }
  TransformRig(file.rig, world_from_source);
  // Cameras at one place cannot triangulate: the usual cause is a file without a pose.
  for (size_t i = 0; i < imported.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      const Eigen::Vector3d ci = file.rig.cameras[i].cam_from_world.inverse(Eigen::Isometry).translation();
      const Eigen::Vector3d cj = file.rig.cameras[j].cam_from_world.inverse(Eigen::Isometry).translation();
      if ((ci - cj).norm() < 1.0)
        return Fail(kCmd, Error{specs[i].second + ": camera '" + specs[i].first + "' is within 1 cm of camera '" +
                                specs[j].first + "' (" + specs[j].second +
                                "): two cameras at one place cannot triangulate (a calibration without a pose?)"});
    }
  if (Violations v = ValidateRig(file.rig); !v.empty()) return Fail(kCmd, ViolationError(a.out + ": not written", v));

  file.notes.push_back("import-rig: " + std::to_string(imported.size()) + " cameras; source unit " + a.source_unit +
                       " (" + Number(*unit_cm) + " cm), spinstrike stereo.yml always cm");
  file.notes.push_back("world_from_source (X = R x_src_cm + t_cm, R row by row, t cm): " + Numbers(world_from_source));
  for (const ImportedCamera& c : imported) file.notes.push_back(c.camera.name + " (" + c.source_kind + "): " + c.detail);
  file.provenance = MakeProvenance(CommandLine(), inputs);
  if (Status s = SaveRig(a.out, file); !s) return Fail(kCmd, s.error());

  std::cout << "import-rig: " << file.rig.cameras.size() << " cameras into the table frame (X = R x_src + t, source unit "
            << a.source_unit << ")\n";
  std::cout << "  camera        source               image      centre x, y, z (cm)        time offset (ms)\n";
  for (size_t i = 0; i < imported.size(); ++i) {
    const RigCamera& c = file.rig.cameras[i];
    const Eigen::Vector3d centre = c.cam_from_world.inverse(Eigen::Isometry).translation();
    char line[256];
    std::snprintf(line, sizeof line, "  %-12s  %-19s  %4dx%-4d  %8.1f %8.1f %8.1f        %.3f\n", c.name.c_str(),
                  imported[i].source_kind.c_str(), c.image_width, c.image_height, centre.x(), centre.y(), centre.z(),
                  c.time_offset_ms);
    std::cout << line;
  }
  std::cout << "wrote: " << a.out << std::endl;
  return kExitOk;
}

void RegisterImportRig(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ImportRigArgs>();
  CLI::App* sub = app.add_subcommand(
      "import-rig",
      "Make a rig.yml (format spinstrike-rig v1, docs/rig.md) from N >= 2 cameras' calibrations as other tools\n"
      "publish them, posed in the table frame. Each --camera NAME=FILE reads one camera (NAME: its name in the\n"
      "camera-detection logs) from:\n"
      "  a ROS camera_info-style YAML (camera_matrix, distortion_coefficients, image_width/height, pose\n"
      "    rotation_matrix + translation: x_cam = R x_src + t);\n"
      "  an OpenCV FileStorage file with K, D, image_width/height (pose R or rvec, T or tvec);\n"
      "  OpenCV's stereo_calib output, FILE = intrinsics.yml,extrinsics.yml#1 (M1, D1, at the source origin)\n"
      "    or #2 (M2, D2 at R, T), with image_width/height added;\n"
      "  a spinstrike stereo.yml, FILE#left or FILE#right (table frame, cm).\n"
      "A file without a pose puts its camera at the source origin. --world-from-source maps the source frame\n"
      "(lengths in cm) into the table frame: X = R x_src_cm + t_cm. Prints each camera's centre in the table\n"
      "frame; on bad input one line naming the file and key, exit 1, nothing written.\n"
      "Example (the bundled lfg cameras, docs/rig.md):\n"
      "  spinstrike import-rig --camera 22276213=data/real/lfg-launcher/cameras/22276213_calibration.yaml ...\n"
      "      --world-from-source=\"-1 0 0 0 -1 0 0 0 1 39.6 36.6 0\" --source-unit m --out configs/rig-lfg.yml");
  sub->add_option("--camera", args->cameras, "NAME=FILE[,FILE...][#SELECTOR]: one camera (repeat, >= 2)")
      ->required()
      ->take_all();
  sub->add_option("--world-from-source", args->world_from_source,
                  "\"r11 r12 r13 r21 r22 r23 r31 r32 r33 tx ty tz\": X_table = R x_src_cm + t_cm (t in cm; default\n"
                  "identity). R must be a rotation (orthonormal to 1e-4, det +1)");
  sub->add_option("--source-unit", args->source_unit,
                  "Length unit of the source files' translations: m (default, ROS), cm, mm, or a number of cm\n"
                  "(e.g. stereo_calib's square size); a spinstrike stereo.yml is always cm")
      ->capture_default_str();
  sub->add_option("--time-offset", args->time_offsets, "NAME=MS: added to that camera's timestamps (repeatable; default 0)")
      ->take_all();
  sub->add_option("--out", args->out, "rig.yml to write")->required();
  AddCommonOptions(*sub, args->common);
  sub->callback([args, &runner] { runner = [args]() -> int { return Run(*args); }; });
}

const bool kRegistered = AddCommand(15, RegisterImportRig);

}  // namespace
}  // namespace spinstrike::cli
