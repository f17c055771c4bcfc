// ImportCameraCalibration: one camera's calibration as other tools publish it (ROS
// camera_info-style YAML, OpenCV FileStorage K/D, OpenCV's stereo_calib M1/D1 + R/T, the
// project's stereo.yml), for import-rig (spinstrike_params; docs/rig.md).
//
// Files are read with cv::FileStorage. YAML that OpenCV's parser rejects (block sequences
// not indented under their key, as PyYAML and ROS write them: "data:\n- 1") is parsed with
// yaml-cpp and re-emitted in a form OpenCV reads, so every format goes through one reader.
#include <yaml-cpp/yaml.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/calib3d.hpp>

#include "spinstrike/rig_import.hpp"

namespace spinstrike {
namespace {

// ---------------------------------------------------------------------------------------
// Reading a foreign FileStorage file

bool AllScalars(const YAML::Node& n) {
  for (const auto& item : n)
    if (!item.IsScalar()) return false;
  return true;
}

// YAML that OpenCV reads: block maps, flow sequences of scalars, indented block sequences
// otherwise; scalars as written (quoted ones quoted, so "7" stays text). Tags are dropped.
// At most *budget nodes (aliases are expanded: a "billion laughs" file must not hang the
// import); false when the budget runs out. yaml-cpp itself limits the nesting depth.
bool EmitForOpenCV(YAML::Emitter& out, const YAML::Node& n, size_t* budget) {
  if (*budget == 0) return false;
  --*budget;
  switch (n.Type()) {
    case YAML::NodeType::Map:
      out << YAML::BeginMap;
      for (const auto& kv : n) {
        out << YAML::Key;
        if (!EmitForOpenCV(out, kv.first, budget)) return false;
        out << YAML::Value;
        if (!EmitForOpenCV(out, kv.second, budget)) return false;
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      if (AllScalars(n)) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& item : n)
        if (!EmitForOpenCV(out, item, budget)) return false;
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") out << YAML::DoubleQuoted << n.Scalar();
      else out << n.Scalar();
      break;
    default:
      out << YAML::Null;
      break;
  }
  return true;
}

// More than any calibration file holds (the lfg files: ~60 nodes).
constexpr size_t kMaxYamlNodes = 100000;

std::string Trimmed(std::string why) {
  while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
  return why;
}

struct SourceFile {
  std::string path;
  cv::FileStorage fs;
  cv::FileNode root;
};

// Opens any FileStorage file (YAML with or without its %YAML header, XML, JSON).
Status OpenSource(const std::string& path, SourceFile* out) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{path + ": file not found"};
  if (std::filesystem::is_directory(path, ec)) return Error{path + ": is a folder, expected a calibration file"};
  auto text = ReadFile(path);
  if (!text) return text.error();
  const size_t first = text->find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return Error{path + ": empty file"};
  out->path = path;
  const char c = (*text)[first];
  try {
    if (c == '<') {
      out->fs.open(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_XML);
    } else if (c == '{') {
      out->fs.open(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_JSON);
    } else {
      const std::string yaml = text->rfind("%YAML", 0) == 0 ? *text : "%YAML:1.0\n---\n" + *text;
      std::string opencv_error;
      try {
        out->fs.open(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
      } catch (const cv::Exception& e) {
        opencv_error = Trimmed(e.err);
      } catch (const std::exception& e) {
        opencv_error = e.what();
      }
      if (!opencv_error.empty()) {
        YAML::Node doc;
        try {
          doc = YAML::Load(*text);
        } catch (const YAML::Exception& e) {
          return Error{path + ": not valid YAML: line " + std::to_string(e.mark.line + 1) + ", column " +
                       std::to_string(e.mark.column + 1) + ": " + e.msg};
        }
        YAML::Emitter emitter;
        size_t budget = kMaxYamlNodes;
        if (!EmitForOpenCV(emitter, doc, &budget))
          return Error{path + ": more than " + std::to_string(kMaxYamlNodes) +
                       " YAML nodes (aliases expanded): not a camera calibration"};
        if (!emitter.good()) return Error{path + ": not readable YAML (" + opencv_error + ")"};
        out->fs.open("%YAML:1.0\n---\n" + std::string(emitter.c_str()) + "\n",
                     cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
      }
    }
  } catch (const cv::Exception& e) {
    return Error{path + ": not a readable FileStorage file: " + Trimmed(e.err)};
  } catch (const std::exception& e) {
    return Error{path + ": not a readable FileStorage file: " + std::string(e.what())};
  }
  if (!out->fs.isOpened()) return Error{path + ": not a readable FileStorage file"};
  out->root = out->fs.root();
  if (!out->root.isMap()) return Error{path + ": expected a map of keys at the top level"};
  return Status::Ok();
}

// The files of one --camera spec, read as one: each key is taken from the first file that
// has it, and every problem names that file and the key.
class Sources {
 public:
  std::string label;  // the files, joined by ','
  std::vector<std::unique_ptr<SourceFile>> files;

  int Holder(const std::string& key) const {
    for (size_t i = 0; i < files.size(); ++i) {
      const cv::FileNode n = files[i]->root[key];
      if (!n.empty() && !n.isNone()) return static_cast<int>(i);
    }
    return -1;
  }
  bool Has(const std::string& key) const { return Holder(key) >= 0; }
  cv::FileNode Node(const std::string& key) const {
    const int h = Holder(key);
    return h < 0 ? cv::FileNode() : files[static_cast<size_t>(h)]->root[key];
  }
  void Fail(const std::string& key, const std::string& what) {
    const int h = Holder(key);
    problems_.push_back((h < 0 ? label : files[static_cast<size_t>(h)]->path) + ": " + key + ": " + what);
  }
  void Missing(const std::string& key, const std::string& expected) { Fail(key, "missing, expected " + expected); }
  bool ok() const { return problems_.empty(); }
  size_t count() const { return problems_.size(); }
  Error ToError() const {
    std::string m;
    for (size_t i = 0; i < problems_.size(); ++i) m += (i ? "; " : "") + problems_[i];
    return Error{m};
  }

  // A matrix of rows x cols (rows < 0: a vector of any length, as a 1xN row): an OpenCV
  // !!opencv-matrix, a flat list, or a ROS-style {rows, cols, data} map. Empty when missing
  // (recorded if required) or bad (recorded).
  cv::Mat Matrix(const std::string& key, int rows, int cols, bool required) {
    const int h = Holder(key);
    const std::string shape =
        rows < 0 ? std::string("list of numbers") : std::to_string(rows) + "x" + std::to_string(cols) + " matrix";
    if (h < 0) {
      if (required) Missing(key, "a " + shape);
      return {};
    }
    SourceFile& f = *files[static_cast<size_t>(h)];
    const cv::FileNode n = f.root[key];
    NodeReader r(f.path);
    cv::Mat m;
    if (n.isMap() && n["dt"].empty()) {  // ROS: rows, cols, data without OpenCV's type
      const int nr = r.Integer(n, "rows", key + ".rows", -1, true), nc = r.Integer(n, "cols", key + ".cols", -1, true);
      const std::vector<double> data = r.Numbers(n, "data", key + ".data", {}, true);
      if (r.ok() && (nr < 0 || nc < 0 || static_cast<size_t>(nr) * static_cast<size_t>(nc) != data.size()))
        r.Fail(key, "expected rows x cols = the number of data values, got " + std::to_string(nr) + " x " +
                        std::to_string(nc) + " and " + std::to_string(data.size()) + " values");
      if (r.ok() && !data.empty()) m = cv::Mat(data, true).reshape(1, nr);
    } else if (n.isSeq() && n.size() == 0) {
      // an empty list: no values (an empty distortion vector)
    } else {
      m = r.Matrix(f.root, key, key, -1, -1);
    }
    for (const std::string& p : r.problems()) problems_.push_back(f.path + ": " + p);
    if (!r.ok()) return {};
    if (rows < 0) {
      if (!m.empty() && m.rows != 1 && m.cols != 1) {
        Fail(key, "expected a list (1xN or Nx1), got " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
        return {};
      }
      return m.empty() ? m : m.reshape(1, 1);
    }
    if (m.rows != rows || m.cols != cols) {
      Fail(key, "expected a " + shape + ", got " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
      return {};
    }
    return m;
  }
  // A vector of exactly n values.
  cv::Mat Vector(const std::string& key, int n, bool required) {
    const size_t before = count();
    cv::Mat v = Matrix(key, -1, -1, required);
    if (v.empty()) {
      if (Has(key) && count() == before) Fail(key, "expected " + std::to_string(n) + " values, got none");
      return {};
    }
    if (static_cast<int>(v.total()) != n) {
      Fail(key, "expected " + std::to_string(n) + " values, got " + std::to_string(v.total()));
      return {};
    }
    return v;
  }
  int Integer(const std::string& key, const std::string& hint) {
    const int h = Holder(key);
    if (h < 0) {
      Missing(key, "an integer" + hint);
      return 0;
    }
    const cv::FileNode n = Node(key);
    if (!n.isInt()) {
      Fail(key, "expected an integer");
      return 0;
    }
    return static_cast<int>(n);
  }

 private:
  std::vector<std::string> problems_;
};

Eigen::Matrix3d ToMatrix3(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m.at<double>(i, j);
  return out;
}

std::vector<double> ToVector(const cv::Mat& m) {
  std::vector<double> out(m.total());
  for (size_t i = 0; i < out.size(); ++i) out[i] = m.at<double>(static_cast<int>(i));
  return out;
}

// A rotation read from a file: orthonormal with det +1 to 1e-4 (values printed with a few
// digits), then the nearest rotation exactly. False when it is not one.
bool AsRotation(const Eigen::Matrix3d& m, Eigen::Matrix3d* R) {
  if (!m.allFinite()) return false;
  if ((m * m.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || m.determinant() <= 0)
    return false;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  *R = svd.matrixU() * svd.matrixV().transpose();
  return true;
}

// `rotation` (3x3) or `rvec` (Rodrigues, 3 values), and `translation` (3 values, source
// units), together or not at all: cam_from_source, identity when absent.
struct PoseKeys {
  const char* rotation;
  const char* rvec;  // nullptr: not accepted
  const char* translation;
  const char* tvec;  // nullptr: not accepted
};

Eigen::Isometry3d ReadPose(Sources& s, const PoseKeys& k, double unit_cm, std::string* detail) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const bool has_R = s.Has(k.rotation), has_rvec = k.rvec && s.Has(k.rvec);
  const bool has_T = s.Has(k.translation), has_tvec = k.tvec && s.Has(k.tvec);
  const std::string rot_names = std::string(k.rotation) + (k.rvec ? std::string(" or ") + k.rvec : "");
  const std::string trans_names = std::string(k.translation) + (k.tvec ? std::string(" or ") + k.tvec : "");
  if (has_R && has_rvec) s.Fail(k.rvec, std::string("given with ") + k.rotation + ": expected one of them");
  if (has_T && has_tvec) s.Fail(k.tvec, std::string("given with ") + k.translation + ": expected one of them");
  const bool any_rot = has_R || has_rvec, any_trans = has_T || has_tvec;
  if (!any_rot && !any_trans) {
    *detail += ", no pose in the file (" + rot_names + ", " + trans_names + "): at the source origin";
    return pose;
  }
  if (!any_rot) {
    s.Missing(k.rotation, "the rotation that goes with " + std::string(has_T ? k.translation : k.tvec));
    return pose;
  }
  if (!any_trans) {
    s.Missing(k.translation, "the translation that goes with " + std::string(has_R ? k.rotation : k.rvec));
    return pose;
  }
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  const char* rot_key = has_R ? k.rotation : k.rvec;
  if (has_R) {
    if (const cv::Mat R = s.Matrix(k.rotation, 3, 3, true); !R.empty()) m = ToMatrix3(R);
  } else if (const cv::Mat rv = s.Vector(k.rvec, 3, true); !rv.empty()) {
    cv::Mat R;
    cv::Rodrigues(rv.reshape(1, 3), R);
    m = ToMatrix3(R);
  }
  Eigen::Matrix3d R;
  if (!AsRotation(m, &R)) s.Fail(rot_key, "expected a rotation matrix (orthonormal, det +1)");
  else pose.linear() = R;
  const char* trans_key = has_T ? k.translation : k.tvec;
  if (const cv::Mat t = s.Vector(trans_key, 3, true); !t.empty())
    pose.translation() = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2)) * unit_cm;
  *detail += std::string(", pose ") + rot_key + ", " + trans_key;
  return pose;
}

// K and D as a camera matrix and OpenCV distortion vector; problems name the keys.
void ReadLens(Sources& s, const std::string& K_key, const std::string& D_key, RigCamera* c) {
  if (const cv::Mat K = s.Matrix(K_key, 3, 3, true); !K.empty()) {
    c->K = ToMatrix3(K);
    if (c->K(2, 2) != 1.0 || c->K(1, 0) != 0.0 || c->K(2, 0) != 0.0 || c->K(2, 1) != 0.0 || !(c->K(0, 0) > 0) ||
        !(c->K(1, 1) > 0))
      s.Fail(K_key, "expected a camera matrix [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  }
  if (!s.Has(D_key)) {
    s.Missing(D_key, "the distortion coefficients (4, 5, 8, 12 or 14 of OpenCV's model; [] for none)");
    return;
  }
  const size_t before = s.count();
  const cv::Mat D = s.Matrix(D_key, -1, -1, true);
  c->D = D.empty() ? std::vector<double>{} : ToVector(D);
  const size_t n = c->D.size();
  if (s.count() == before && n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    s.Fail(D_key, "expected 4, 5, 8, 12 or 14 distortion coefficients (OpenCV's model), got " + std::to_string(n));
}

void ReadImageSize(Sources& s, RigCamera* c, const std::string& hint) {
  c->image_width = s.Integer("image_width", hint);
  c->image_height = s.Integer("image_height", hint);
  if (s.Has("image_width") && s.Node("image_width").isInt() && c->image_width <= 0)
    s.Fail("image_width", "expected a positive number of pixels");
  if (s.Has("image_height") && s.Node("image_height").isInt() && c->image_height <= 0)
    s.Fail("image_height", "expected a positive number of pixels");
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

Error NoSelector(const std::string& spec, const std::string& selector) {
  return Error{spec + ": '#" + selector + "': selectors are for stereo_calib files (#1, #2) and stereo.yml (#left, #right)"};
}

Result<ImportedCamera> ImportStereoYml(const std::string& path, const std::string& selector) {
  if (!selector.empty() && selector != "left" && selector != "right")
    return Error{path + ": '#" + selector + "': a stereo.yml holds #left and #right"};
  auto rig = LoadRig(path);  // a stereo.yml as the two-camera rig left, right
  if (!rig) return rig.error();
  ImportedCamera out;
  out.camera = rig->rig.cameras[selector == "right" ? 1 : 0];
  out.source_kind = "spinstrike-stereo";
  out.detail = path + (selector.empty() ? "#left" : "#" + selector) +
               ": spinstrike stereo.yml (table frame, cm; --source-unit does not apply)";
  return out;
}

}  // namespace

Result<ImportedCamera> ImportCameraCalibration(const std::string& spec, const std::string& name,
                                               double source_unit_cm) {
  if (!(source_unit_cm > 0) || !std::isfinite(source_unit_cm))
    return Error{spec + ": the source unit must be a positive number of cm"};
  std::string files_part = spec, selector;
  if (const size_t hash = spec.rfind('#'); hash != std::string::npos) {
    files_part = spec.substr(0, hash);
    selector = spec.substr(hash + 1);
  }
  std::vector<std::string> paths;
  for (size_t start = 0;;) {
    const size_t comma = files_part.find(',', start);
    paths.push_back(files_part.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (const std::string& p : paths)
    if (p.empty()) return Error{spec + ": expected FILE[,FILE...][#SELECTOR] (an empty file name)"};

  Sources s;
  s.label = files_part;
  std::vector<std::string> open_errors;
  for (const std::string& p : paths) {
    auto f = std::make_unique<SourceFile>();
    if (Status st = OpenSource(p, f.get()); !st) open_errors.push_back(st.error().message);
    else s.files.push_back(std::move(f));
  }
  if (!open_errors.empty()) return Error{Join(open_errors, "; ")};

  // Another spinstrike file: a stereo.yml is two cameras; the others are no calibration.
  for (const auto& f : s.files) {
    const cv::FileNode fmt = f->root["format"];
    if (!fmt.isString() || fmt.string().rfind("spinstrike-", 0) != 0) continue;
    if (fmt.string() != kStereoFormat)
      return Error{f->path + ": format: '" + fmt.string() + "' is not a camera calibration (expected a " +
                   kStereoFormat + " stereo.yml, a ROS camera_info YAML or an OpenCV K/D file)"};
    if (s.files.size() != 1) return Error{spec + ": a stereo.yml is read alone, not joined with other files"};
    auto cam = ImportStereoYml(f->path, selector);
    if (cam) cam->camera.name = name;
    return cam;
  }

  ImportedCamera out;
  RigCamera& c = out.camera;
  c.name = name;
  std::string& detail = out.detail;
  if (s.Has("camera_matrix")) {
    // ROS camera_info style (also what OpenCV's calibration sample writes): the pose, where
    // given, is rotation_matrix / translation, x_cam = R x_src + t.
    out.source_kind = "ros";
    if (!selector.empty()) return NoSelector(spec, selector);
    detail = files_part + ": ROS camera_info YAML (camera_matrix, distortion_coefficients";
    if (const cv::FileNode m = s.Node("distortion_model"); !m.empty() && !m.isNone()) {
      const std::string model = m.isString() ? m.string() : "";
      if (model != "plumb_bob" && model != "radtan" && model != "rational_polynomial")
        s.Fail("distortion_model", "'" + model + "' is not OpenCV's lens model (expected plumb_bob, radtan or "
                                                "rational_polynomial; a fisheye/equidistant lens cannot be imported)");
    }
    ReadLens(s, "camera_matrix", "distortion_coefficients", &c);
    detail += ")";
    ReadImageSize(s, &c, "");
    c.cam_from_world = ReadPose(s, {"rotation_matrix", nullptr, "translation", nullptr}, source_unit_cm, &detail);
  } else if (s.Has("K")) {
    out.source_kind = "opencv";
    if (!selector.empty()) return NoSelector(spec, selector);
    detail = files_part + ": OpenCV FileStorage (K, D";
    ReadLens(s, "K", "D", &c);
    detail += ")";
    ReadImageSize(s, &c, " (the image size in pixels: add image_width and image_height to the file)");
    c.cam_from_world = ReadPose(s, {"R", "rvec", "T", "tvec"}, source_unit_cm, &detail);
  } else if (s.Has("M1")) {
    // OpenCV's stereo_calib sample: intrinsics.yml (M1 D1 M2 D2), extrinsics.yml (R T ...);
    // camera 1 at the source origin, camera 2 at x2 = R x1 + T.
    out.source_kind = "opencv-stereo_calib";
    if (!selector.empty() && selector != "1" && selector != "2")
      return Error{spec + ": '#" + selector + "': a stereo_calib calibration holds cameras #1 and #2"};
    const bool second = selector == "2";
    detail = files_part + (second ? "#2" : "#1") + ": OpenCV stereo_calib (" + (second ? "M2, D2" : "M1, D1");
    ReadLens(s, second ? "M2" : "M1", second ? "D2" : "D1", &c);
    detail += ")";
    ReadImageSize(s, &c, " (stereo_calib does not write the image size: add image_width and image_height)");
    if (second) {
      if (!s.Has("R")) s.Missing("R", "the rotation from camera 1 to camera 2 (extrinsics.yml)");
      if (!s.Has("T")) s.Missing("T", "the translation from camera 1 to camera 2 (extrinsics.yml)");
      if (s.Has("R") && s.Has("T"))
        c.cam_from_world = ReadPose(s, {"R", nullptr, "T", nullptr}, source_unit_cm, &detail);
    } else {
      detail += ", at the source origin";
    }
  } else {
    return Error{files_part + ": camera_matrix: missing, expected a camera calibration: camera_matrix (ROS "
                              "camera_info), K and D (OpenCV), M1 and D1 (OpenCV's stereo_calib) or a spinstrike "
                              "stereo.yml"};
  }
  if (!s.ok()) return s.ToError();
  if (source_unit_cm != 1.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", lengths x %g cm", source_unit_cm);
    detail += buf;
  }
  return out;
}

}  // namespace spinstrike
