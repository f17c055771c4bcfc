#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "spinstrike/io.hpp"

#ifndef SPINSTRIKE_VERSION
#define SPINSTRIKE_VERSION "unknown"
#endif

namespace spinstrike {

Result<ParamFile> OpenParamFile(const std::string& path, const std::string& expected_format,
                                const std::vector<int>& versions) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{path + ": file not found"};
  if (std::filesystem::is_directory(path, ec)) return Error{path + ": is a folder, expected a YAML file"};
  ParamFile pf;
  pf.path = path;
  try {
    // Read as YAML whatever the extension; OpenCV would otherwise guess from the name.
    auto text = ReadFile(path);
    if (!text) return text.error();
    if (text->find_first_not_of(" \t\r\n") == std::string::npos) return Error{path + ": empty file"};
    if (text->rfind("%YAML", 0) != 0) *text = "%YAML:1.0\n---\n" + *text;
    if (!pf.fs.open(*text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML))
      return Error{path + ": not a readable YAML file"};
  } catch (const cv::Exception& e) {
    std::string why = e.err;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    return Error{path + ": not valid YAML: " + why};
  } catch (const std::exception& e) {
    // OpenCV 4.6's parser lets some malformed inputs escape as std::length_error (found by
    // fuzzing; tests/io/regressions/).
    return Error{path + ": not valid YAML: the parser failed (" + std::string(e.what()) + ")"};
  }
  const cv::FileNode root = pf.fs.root();
  if (!root.isMap()) return Error{path + ": expected a YAML map of keys at the top level"};
  const cv::FileNode fmt = root["format"];
  if (fmt.empty() || fmt.isNone()) return Error{path + ": key 'format': missing, expected '" + expected_format + "'"};
  if (!fmt.isString() || fmt.string() != expected_format)
    return Error{path + ": key 'format': expected '" + expected_format + "', got '" +
                 (fmt.isString() ? fmt.string() : std::string("(not text)")) + "'"};
  const cv::FileNode ver = root["version"];
  std::string supported;
  for (int v : versions) supported += (supported.empty() ? "" : ", ") + std::to_string(v);
  if (ver.empty() || ver.isNone()) return Error{path + ": key 'version': missing, expected " + supported};
  if (!ver.isInt()) return Error{path + ": key 'version': expected an integer (" + supported + ")"};
  pf.version = static_cast<int>(ver);
  bool known = false;
  for (int v : versions) known = known || v == pf.version;
  if (!known)
    return Error{path + ": key 'version': unsupported version " + std::to_string(pf.version) +
                 " (this build reads " + supported + ")"};
  return pf;
}

void NodeReader::Fail(const std::string& path, const std::string& what) { problems_.push_back(path + ": " + what); }

namespace {
// parent[key], or an empty node when `parent` is not a map: cv::FileNode::operator[] on a
// scalar or a sequence throws (found by fuzz_params: "ball: 3" crashed every loader).
// The problem is recorded once, on the parent's path.
bool ChildOf(const cv::FileNode& parent, const std::string& key, const std::string& path,
             std::vector<std::string>& problems, cv::FileNode* out) {
  if (parent.isMap()) {
    *out = parent[key];
    return true;
  }
  if (parent.empty() || parent.isNone()) {  // an absent optional section: its keys are absent too
    *out = cv::FileNode();
    return true;
  }
  const size_t dot = path.rfind('.');
  const std::string msg = (dot == std::string::npos ? std::string("(top level)") : path.substr(0, dot)) +
                          ": expected a map of keys (with " + key + ")";
  if (std::find(problems.begin(), problems.end(), msg) == problems.end()) problems.push_back(msg);
  return false;
}
}  // namespace

double NodeReader::Number(const cv::FileNode& parent, const std::string& key, const std::string& path,
                          double fallback, bool required) {
  cv::FileNode n;
  if (!ChildOf(parent, key, path, problems_, &n)) return fallback;
  if (n.empty() || n.isNone()) {
    if (required) Fail(path, "missing, expected a number");
    return fallback;
  }
  if (!n.isReal() && !n.isInt()) {
    Fail(path, "expected a number");
    return fallback;
  }
  const double v = static_cast<double>(n);
  if (!std::isfinite(v)) {
    Fail(path, "expected a finite number");
    return fallback;
  }
  return v;
}

int NodeReader::Integer(const cv::FileNode& parent, const std::string& key, const std::string& path, int fallback,
                        bool required) {
  cv::FileNode n;
  if (!ChildOf(parent, key, path, problems_, &n)) return fallback;
  if (n.empty() || n.isNone()) {
    if (required) Fail(path, "missing, expected an integer");
    return fallback;
  }
  if (!n.isInt()) {
    Fail(path, "expected an integer");
    return fallback;
  }
  return static_cast<int>(n);
}

std::string NodeReader::Text(const cv::FileNode& parent, const std::string& key, const std::string& path,
                             const std::string& fallback, bool required) {
  cv::FileNode n;
  if (!ChildOf(parent, key, path, problems_, &n)) return fallback;
  if (n.empty() || n.isNone()) {
    if (required) Fail(path, "missing, expected text");
    return fallback;
  }
  if (!n.isString()) {
    Fail(path, "expected text");
    return fallback;
  }
  return n.string();
}

std::vector<double> NodeReader::Numbers(const cv::FileNode& parent, const std::string& key,
                                        const std::string& path, const std::vector<double>& fallback,
                                        bool required) {
  cv::FileNode n;
  if (!ChildOf(parent, key, path, problems_, &n)) return fallback;
  if (n.empty() || n.isNone()) {
    if (required) Fail(path, "missing, expected a list of numbers");
    return fallback;
  }
  if (!n.isSeq()) {
    Fail(path, "expected a list of numbers like [1, 2, 3]");
    return fallback;
  }
  std::vector<double> out;
  for (const auto& item : n) {
    if (!item.isReal() && !item.isInt()) {
      Fail(path, "expected a list of numbers");
      return fallback;
    }
    const double v = static_cast<double>(item);
    if (!std::isfinite(v)) {
      Fail(path, "expected finite numbers");
      return fallback;
    }
    out.push_back(v);
  }
  return out;
}

cv::Mat NodeReader::Matrix(const cv::FileNode& parent, const std::string& key, const std::string& path, int rows,
                           int cols, bool required) {
  cv::FileNode n;
  if (!ChildOf(parent, key, path, problems_, &n)) return {};
  if (n.empty() || n.isNone()) {
    if (required) Fail(path, "missing, expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix");
    return {};
  }
  cv::Mat m;
  try {
    if (n.isSeq()) {
      std::vector<double> v;
      for (const auto& item : n) {
        if (!item.isReal() && !item.isInt()) {
          Fail(path, "expected numbers");
          return {};
        }
        v.push_back(static_cast<double>(item));
      }
      m = cv::Mat(v, true).reshape(1, rows > 0 ? rows : 1);
    } else {
      // OpenCV allocates rows x cols before it reads the data: rows: 1e9 would ask for
      // gigabytes (found by fuzz_params). The header must match the data first.
      if (!n.isMap()) {
        Fail(path, "expected an OpenCV matrix (!!opencv-matrix) or a list of numbers");
        return {};
      }
      const cv::FileNode nr = n["rows"], nc = n["cols"], nd = n["data"];
      if (!nr.isInt() || !nc.isInt() || !nd.isSeq() || static_cast<int>(nr) < 0 || static_cast<int>(nc) < 0 ||
          static_cast<long long>(static_cast<int>(nr)) * static_cast<int>(nc) != static_cast<long long>(nd.size())) {
        Fail(path, "expected an OpenCV matrix whose rows x cols equals the number of data values");
        return {};
      }
      n >> m;
    }
  } catch (const std::exception&) {  // cv::Exception, or bad_alloc
    Fail(path, "expected an OpenCV matrix (!!opencv-matrix)");
    return {};
  }
  if (m.empty()) {
    Fail(path, "expected an OpenCV matrix (!!opencv-matrix)");
    return {};
  }
  m.convertTo(m, CV_64F);
  if ((rows > 0 && m.rows != rows) || (cols > 0 && m.cols != cols)) {
    Fail(path, "expected a " + (rows > 0 ? std::to_string(rows) : std::string("N")) + "x" +
                   (cols > 0 ? std::to_string(cols) : std::string("N")) + " matrix, got " + std::to_string(m.rows) +
                   "x" + std::to_string(m.cols));
    return {};
  }
  if (!cv::checkRange(m)) {
    Fail(path, "contains a non-finite number");
    return {};
  }
  return m;
}

void NodeReader::RejectUnknownKeys(const cv::FileNode& map, const std::string& path,
                                   const std::vector<std::string>& known) {
  if (!map.isMap()) return;
  for (const auto& child : map) {
    const std::string name = child.name();
    bool found = false;
    for (const auto& k : known) found = found || k == name;
    if (!found) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      Fail(path.empty() ? name : path + "." + name, "unknown key (known here: " + list + ")");
    }
  }
}

Error NodeReader::ToError() const {
  std::string msg = file_ + ": ";
  for (size_t i = 0; i < problems_.size(); ++i) msg += (i ? "; " : "") + problems_[i];
  return Error{msg};
}

Status WriteParamFile(const std::string& path, const std::string& format, int version,
                      const std::function<void(cv::FileStorage&)>& fill) {
  std::string text;
  try {
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    fs << "format" << format << "version" << version;
    fill(fs);
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return Error{path + ": cannot serialise: " + e.err};
  }
  return WriteFileAtomically(path, text);
}

std::string HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "missing";
  std::uint64_t h = 1469598103934665603ULL;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ULL;
    }
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

Provenance MakeProvenance(const std::string& command, const std::vector<std::string>& input_paths) {
  Provenance p;
  p.command = command;
  for (const auto& path : input_paths) p.inputs.emplace_back(path, HashFile(path));
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  p.created_utc = buf;
  p.project_version = SPINSTRIKE_VERSION;
  return p;
}

void WriteProvenance(cv::FileStorage& fs, const Provenance& p) {
  fs << "provenance" << "{";
  fs << "command" << p.command;
  fs << "project_version" << p.project_version;
  if (!p.created_utc.empty()) fs << "created_utc" << p.created_utc;  // omitted for byte-reproducible outputs
  fs << "inputs" << "[";
  for (const auto& [path, hash] : p.inputs) fs << "{" << "path" << path << "fnv1a64" << hash << "}";
  fs << "]";
  fs << "}";
}

}  // namespace spinstrike
