// fuzzy.yml load/save (spinstrike_params).
#include <opencv2/core.hpp>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

std::string Join(const std::array<const char*, kFuzzySets>& labels) {
  std::string s;
  for (const char* l : labels) s += (s.empty() ? "" : ", ") + std::string(l);
  return s;
}

void ReadVariable(NodeReader& reader, const cv::FileNode& parent, const std::string& key, const std::string& path,
                  const std::array<const char*, kFuzzySets>& labels, FuzzyVariable& var) {
  const cv::FileNode node = parent[key];
  if (node.empty() || node.isNone()) {
    reader.Fail(path, "missing, expected a map with range and sets");
    return;
  }
  if (!node.isMap()) {
    reader.Fail(path, "expected a map with range and sets");
    return;
  }
  reader.RejectUnknownKeys(node, path, {"range", "sets"});
  const auto range = reader.Numbers(node, "range", path + ".range", {}, true);
  if (!range.empty() && range.size() != 2) reader.Fail(path + ".range", "expected [min, max]");
  if (range.size() == 2) {
    var.min = range[0];
    var.max = range[1];
  }
  const cv::FileNode sets = node["sets"];
  if (sets.empty() || sets.isNone() || !sets.isMap()) {
    reader.Fail(path + ".sets", "missing, expected a map " + Join(labels) + " of [a, b, c, d]");
    return;
  }
  std::vector<std::string> known(labels.begin(), labels.end());
  reader.RejectUnknownKeys(sets, path + ".sets", known);
  for (size_t i = 0; i < labels.size(); ++i) {
    const std::string k = path + ".sets." + labels[i];
    const auto v = reader.Numbers(sets, labels[i], k, {}, true);
    if (v.empty()) continue;
    if (v.size() != 4) {
      reader.Fail(k, "expected 4 break points [a, b, c, d] (a triangle repeats its peak: [a, b, b, d]), got " +
                         std::to_string(v.size()));
      continue;
    }
    var.sets[i] = {v[0], v[1], v[2], v[3]};
  }
}

void ReadRules(NodeReader& reader, const cv::FileNode& parent, const std::string& path,
               const std::array<const char*, kFuzzySets>& labels, RuleTable& rules) {
  const cv::FileNode node = parent["rules"];
  const std::string expect = "expected 5 rows (z_hp Z_L..Z_H) of 5 labels (s W_S..W_B) from " + Join(labels);
  if (node.empty() || node.isNone()) {
    reader.Fail(path, "missing, " + expect);
    return;
  }
  if (!node.isSeq() || node.size() != static_cast<size_t>(kFuzzySets)) {
    reader.Fail(path, expect + (node.isSeq() ? ", got " + std::to_string(node.size()) + " rows" : ""));
    return;
  }
  for (int i = 0; i < kFuzzySets; ++i) {
    const cv::FileNode row = node[i];
    const std::string rk = path + "[" + std::to_string(i) + "] (" + kZLabels[static_cast<size_t>(i)] + ")";
    if (!row.isSeq() || row.size() != static_cast<size_t>(kFuzzySets)) {
      reader.Fail(rk, "expected 5 labels (W_S..W_B)" + (row.isSeq() ? ", got " + std::to_string(row.size()) : ""));
      continue;
    }
    for (int j = 0; j < kFuzzySets; ++j) {
      const cv::FileNode cell = row[j];
      const std::string ck = rk + "[" + std::to_string(j) + "] (" + kSpinLabels[static_cast<size_t>(j)] + ")";
      if (!cell.isString()) {
        reader.Fail(ck, "expected a label from " + Join(labels));
        continue;
      }
      const std::string label = cell.string();
      int index = -1;
      for (int k = 0; k < kFuzzySets; ++k)
        if (label == labels[static_cast<size_t>(k)]) index = k;
      if (index < 0) {
        reader.Fail(ck, "unknown label '" + label + "', expected one of " + Join(labels));
        continue;
      }
      rules[static_cast<size_t>(i)][static_cast<size_t>(j)] = index;
    }
  }
}

void ReadController(NodeReader& reader, const cv::FileNode& root, const std::string& key, SpinClass spin,
                    SpinController& ctl) {
  const cv::FileNode node = root[key];
  if (node.empty() || node.isNone() || !node.isMap()) {
    reader.Fail(key, "missing, expected a map with spin_per_s, tilt_deg and rules");
    return;
  }
  reader.RejectUnknownKeys(node, key, {"spin_per_s", "tilt_deg", "rules"});
  ReadVariable(reader, node, "spin_per_s", key + ".spin_per_s", kSpinLabels, ctl.spin_per_s);
  ReadVariable(reader, node, "tilt_deg", key + ".tilt_deg", OutputLabels(spin), ctl.tilt_deg);
  ReadRules(reader, node, key + ".rules", OutputLabels(spin), ctl.rules);
}

void WriteVariable(cv::FileStorage& fs, const std::string& key, const std::array<const char*, kFuzzySets>& labels,
                   const FuzzyVariable& var) {
  fs << key << "{";
  fs << "range" << "[:" << var.min << var.max << "]";
  fs << "sets" << "{";
  for (size_t i = 0; i < labels.size(); ++i) {
    const MembershipSet& s = var.sets[i];
    fs << labels[i] << "[:" << s.a << s.b << s.c << s.d << "]";
  }
  fs << "}";
  fs << "}";
}

void WriteController(cv::FileStorage& fs, const std::string& key, SpinClass spin, const SpinController& ctl) {
  const auto& labels = OutputLabels(spin);
  fs << key << "{";
  WriteVariable(fs, "spin_per_s", kSpinLabels, ctl.spin_per_s);
  WriteVariable(fs, "tilt_deg", labels, ctl.tilt_deg);
  fs << "rules" << "[";
  for (const auto& row : ctl.rules) {
    fs << "[:";
    for (int k : row) fs << labels[static_cast<size_t>(k)];
    fs << "]";
  }
  fs << "]";
  fs << "}";
}

}  // namespace

Result<FuzzyParams> LoadFuzzyParams(const std::string& path) {
  auto file = OpenParamFile(path, kFuzzyFormat, {kFuzzyVersion});
  if (!file) return file.error();
  const cv::FileNode root = file->fs.root();
  NodeReader reader(path);
  reader.RejectUnknownKeys(root, "",
                           {"format", "version", "description", "provenance", "z_hp_cm", "topspin", "backspin"});
  FuzzyParams p;
  ReadVariable(reader, root, "z_hp_cm", "z_hp_cm", kZLabels, p.z_hp_cm);
  ReadController(reader, root, "topspin", SpinClass::kTop, p.top);
  ReadController(reader, root, "backspin", SpinClass::kBack, p.back);
  if (!reader.ok()) return reader.ToError();
  const auto problems = p.Validate();
  for (const auto& problem : problems) reader.Fail(problem.substr(0, problem.find(": ")), problem.substr(problem.find(": ") + 2));
  if (!reader.ok()) return reader.ToError();
  return p;
}

Status SaveFuzzyParams(const std::string& path, const FuzzyParams& params, const std::string& command,
                       const std::vector<std::string>& input_paths) {
  const auto problems = params.Validate();
  if (!problems.empty()) return Error{path + ": refusing to write invalid fuzzy parameters: " + problems.front()};
  const Provenance provenance = MakeProvenance(command, input_paths);
  return WriteParamFile(path, kFuzzyFormat, kFuzzyVersion, [&](cv::FileStorage& fs) {
    WriteProvenance(fs, provenance);
    WriteVariable(fs, "z_hp_cm", kZLabels, params.z_hp_cm);
    WriteController(fs, "topspin", SpinClass::kTop, params.top);
    WriteController(fs, "backspin", SpinClass::kBack, params.back);
  });
}

}  // namespace spinstrike
