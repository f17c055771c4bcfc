// rig.yml load/save (a stereo.yml read as the two-camera rig) and TransformRig (spinstrike_params).
#include <cmath>
#include <utility>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

const std::vector<std::string> kRigTopKeys = {"format", "version", "description", "units", "cameras", "notes",
                                              "provenance"};
const std::vector<std::string> kRigCameraKeys = {"name", "image_width", "image_height", "K", "D",
                                                 "R_cam_from_world", "t_cam_from_world_cm", "time_offset_ms"};

cv::Mat ToMat(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.at<double>(i, j) = m(i, j);
  return out;
}

cv::Mat ToMat(const Eigen::Vector3d& v) { return (cv::Mat_<double>(3, 1) << v.x(), v.y(), v.z()); }

Eigen::Matrix3d ToMatrix3(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m.at<double>(i, j);
  return out;
}

// The `format` of a YAML file, "" when it has none or cannot be read (the loader that
// follows reports why).
std::string PeekFormat(const std::string& path) {
  auto text = ReadFile(path);
  if (!text) return "";
  if (text->rfind("%YAML", 0) != 0) *text = "%YAML:1.0\n---\n" + *text;
  try {
    cv::FileStorage fs(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    const cv::FileNode root = fs.root();
    if (!root.isMap()) return "";
    const cv::FileNode f = root["format"];
    return f.isString() ? f.string() : "";
  } catch (const std::exception&) {
    return "";
  }
}

// A camera's name: text, or an integer (a camera serial written without quotes).
std::string ReadName(NodeReader& r, const cv::FileNode& cam, const std::string& at) {
  const cv::FileNode n = cam["name"];
  if (n.isInt()) return std::to_string(static_cast<int>(n));
  return r.Text(cam, "name", at + "name", "", true);
}

// D: a row or column of coefficients, or an empty list / 0x0 matrix (no distortion).
std::vector<double> ReadDistortion(NodeReader& r, const cv::FileNode& cam, const std::string& key) {
  const cv::FileNode n = cam["D"];
  if (n.empty() || n.isNone()) {
    r.Fail(key, "missing, expected the distortion coefficients (a 1xN matrix, or [] for none)");
    return {};
  }
  if (n.isSeq() && n.size() == 0) return {};
  if (n.isMap() && n["data"].isSeq() && n["data"].size() == 0) return {};
  const cv::Mat d = r.Matrix(cam, "D", key, -1, -1);
  if (d.empty()) return {};
  if (d.rows != 1 && d.cols != 1) {
    r.Fail(key, "expected a 1xN row of distortion coefficients, got " + std::to_string(d.rows) + "x" +
                    std::to_string(d.cols));
    return {};
  }
  std::vector<double> out(d.total());
  for (size_t i = 0; i < out.size(); ++i) out[i] = d.at<double>(static_cast<int>(i));
  return out;
}

void ReadProvenance(NodeReader& r, const cv::FileNode& root, Provenance* p) {
  const cv::FileNode n = root["provenance"];
  if (n.empty() || n.isNone()) return;
  if (!n.isMap()) {
    r.Fail("provenance", "expected a map (command, project_version, created_utc, inputs)");
    return;
  }
  p->command = r.Text(n, "command", "provenance.command", "");
  p->project_version = r.Text(n, "project_version", "provenance.project_version", "");
  p->created_utc = r.Text(n, "created_utc", "provenance.created_utc", "");
  const cv::FileNode inputs = n["inputs"];
  if (inputs.empty() || inputs.isNone()) return;
  if (!inputs.isSeq()) {
    r.Fail("provenance.inputs", "expected a list of {path, fnv1a64}");
    return;
  }
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    const std::string at = "provenance.inputs[" + std::to_string(i) + "]";
    const cv::FileNode in = inputs[i];
    if (!in.isMap()) {
      r.Fail(at, "expected a map {path, fnv1a64}");
      continue;
    }
    p->inputs.emplace_back(r.Text(in, "path", at + ".path", "", true), r.Text(in, "fnv1a64", at + ".fnv1a64", ""));
  }
}

// "stereo calibration: K1: ..." (ToStereoGeometry's messages) -> "K1: ...".
std::string WithoutStereoPrefix(const std::string& m) {
  const std::string prefix = "stereo calibration: ";
  return m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m;
}

Result<RigFile> LoadStereoAsRig(const std::string& path) {
  auto calib = LoadStereoCalibration(path);
  if (!calib) return calib.error();
  auto g = ToStereoGeometry(*calib);
  if (!g) return Error{path + ": " + WithoutStereoPrefix(g.error().message)};
  RigFile f;
  f.rig = RigFromStereo(*g, "left", "right");
  if (Violations v = ValidateRig(f.rig); !v.empty()) return ViolationError(path, v);
  f.notes.push_back(path + ": a stereo.yml (spinstrike-stereo) read as the two-camera rig left, right");
  f.provenance = calib->provenance;
  return f;
}

}  // namespace

Result<RigFile> LoadRig(const std::string& path) {
  if (PeekFormat(path) == kStereoFormat) return LoadStereoAsRig(path);
  auto pf = OpenParamFile(path, kRigFormat, {kRigVersion});
  if (!pf) return pf.error();
  const cv::FileNode root = pf->fs.root();
  NodeReader r(path);
  r.RejectUnknownKeys(root, "", kRigTopKeys);
  RigFile f;
  std::vector<bool> clean;  // cameras read without a problem: ValidateRig speaks for these
  const cv::FileNode cams = root["cameras"];
  const bool have_list = cams.isSeq();
  if (cams.empty() || cams.isNone()) {
    r.Fail("cameras", "missing, expected a list of at least 2 cameras");
  } else if (!cams.isSeq()) {
    r.Fail("cameras", "expected a list of cameras (- name: ..., image_width: ..., K: ...)");
  } else {
    for (int i = 0; i < static_cast<int>(cams.size()); ++i) {
      const std::string at = "cameras[" + std::to_string(i) + "].";
      const size_t before = r.problems().size();
      const cv::FileNode cam = cams[i];
      RigCamera c;
      if (!cam.isMap()) {
        r.Fail("cameras[" + std::to_string(i) + "]", "expected a map of " + std::to_string(kRigCameraKeys.size()) +
                                                         " keys (name, image_width, ..., t_cam_from_world_cm)");
      } else {
        r.RejectUnknownKeys(cam, "cameras[" + std::to_string(i) + "]", kRigCameraKeys);
        c.name = ReadName(r, cam, at);
        c.image_width = r.Integer(cam, "image_width", at + "image_width", 0, true);
        c.image_height = r.Integer(cam, "image_height", at + "image_height", 0, true);
        if (const cv::Mat K = r.Matrix(cam, "K", at + "K", 3, 3); !K.empty()) c.K = ToMatrix3(K);
        c.D = ReadDistortion(r, cam, at + "D");
        const cv::Mat R = r.Matrix(cam, "R_cam_from_world", at + "R_cam_from_world", 3, 3);
        const cv::Mat t = r.Matrix(cam, "t_cam_from_world_cm", at + "t_cam_from_world_cm", -1, -1);
        if (!R.empty()) c.cam_from_world.linear() = ToMatrix3(R);
        if (!t.empty()) {
          if (t.total() != 3 || (t.rows != 1 && t.cols != 1)) {
            r.Fail(at + "t_cam_from_world_cm", "expected 3 values (a 3x1 matrix), got " + std::to_string(t.rows) +
                                                   "x" + std::to_string(t.cols));
          } else {
            c.cam_from_world.translation() = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
          }
        }
        c.time_offset_ms = r.Number(cam, "time_offset_ms", at + "time_offset_ms", 0.0);
      }
      clean.push_back(r.problems().size() == before);
      f.rig.cameras.push_back(c);
    }
  }
  // The rig's own checks (at least 2 cameras, names, K, D, rotations), for the cameras read
  // cleanly: a camera with a bad key already has its message.
  for (const std::string& v : ValidateRig(f.rig)) {
    bool keep = have_list;
    if (v.rfind("cameras[", 0) == 0) {
      const size_t i = static_cast<size_t>(std::stoul(v.substr(8)));
      keep = i < clean.size() && clean[i];
    }
    if (!keep) continue;
    const size_t colon = v.find(": ");
    r.Fail(colon == std::string::npos ? v : v.substr(0, colon), colon == std::string::npos ? "" : v.substr(colon + 2));
  }
  const cv::FileNode notes = root["notes"];
  if (!notes.empty() && !notes.isNone()) {
    if (!notes.isSeq()) {
      r.Fail("notes", "expected a list of text lines");
    } else {
      for (int i = 0; i < static_cast<int>(notes.size()); ++i) {
        if (notes[i].isString()) f.notes.push_back(notes[i].string());
        else r.Fail("notes[" + std::to_string(i) + "]", "expected text");
      }
    }
  }
  ReadProvenance(r, root, &f.provenance);
  if (!r.ok()) return r.ToError();
  return f;
}

Status SaveRig(const std::string& path, const RigFile& file) {
  if (Violations v = ValidateRig(file.rig); !v.empty()) return ViolationError(path + ": not written", v);
  return WriteParamFile(path, kRigFormat, kRigVersion, [&](cv::FileStorage& fs) {
    fs << "units" << "lengths cm (t_cam_from_world_cm), times ms, pixels (OpenCV); x_cam = R x_world + t";
    fs << "cameras" << "[";
    for (const RigCamera& c : file.rig.cameras) {
      fs << "{";
      fs << "name" << c.name << "image_width" << c.image_width << "image_height" << c.image_height;
      fs << "K" << ToMat(c.K);
      if (c.D.empty()) fs << "D" << "[" << "]";
      else fs << "D" << cv::Mat(c.D, true).reshape(1, 1);
      fs << "R_cam_from_world" << ToMat(Eigen::Matrix3d(c.cam_from_world.linear()));
      fs << "t_cam_from_world_cm" << ToMat(Eigen::Vector3d(c.cam_from_world.translation()));
      fs << "time_offset_ms" << c.time_offset_ms;
      fs << "}";
    }
    fs << "]";
    fs << "notes" << "[";
    for (const std::string& n : file.notes) fs << n;
    fs << "]";
    WriteProvenance(fs, file.provenance);
  });
}

void TransformRig(RigGeometry& rig, const Eigen::Isometry3d& world_from_source) {
  const Eigen::Isometry3d source_from_world = world_from_source.inverse(Eigen::Isometry);
  for (RigCamera& c : rig.cameras) c.cam_from_world = c.cam_from_world * source_from_world;
}

}  // namespace spinstrike
