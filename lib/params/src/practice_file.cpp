// practice.yml load/save (spinstrike_params).
#include <opencv2/core.hpp>

#include <cmath>

#include "spinstrike/params.hpp"

namespace spinstrike {
namespace {

constexpr double kMaxOffsetDeg = 45.0;
constexpr size_t kMaxOffsets = 1000;

const std::vector<double>& OffsetsOf(const PracticePlan& p, SpinClass spin) { return spin == SpinClass::kTop ? p.top_offsets_deg : p.back_offsets_deg; }

}  // namespace

double PracticePlan::Offset(SpinClass spin, int k) const noexcept {
  if (spin == SpinClass::kNone || k < 0) return 0.0;
  const std::vector<double>& o = OffsetsOf(*this, spin);
  return o.empty() ? 0.0 : o[static_cast<size_t>(k) % o.size()];
}

Violations PracticePlan::Validate() const {
  std::vector<std::string> out;
  for (auto [key, list] : {std::pair{"topspin_offsets_deg", &top_offsets_deg}, {"backspin_offsets_deg", &back_offsets_deg}}) {
    if (list->size() > kMaxOffsets) out.push_back(std::string(key) + ": at most 1000 offsets");
    for (size_t i = 0; i < list->size(); ++i)
      if (!(std::abs((*list)[i]) <= kMaxOffsetDeg)) {
        out.push_back(std::string(key) + "[" + std::to_string(i) + "]: expected a finite offset within +-45 deg");
        break;
      }
  }
  return out;
}

Result<PracticePlan> LoadPracticePlan(const std::string& path) {
  auto file = OpenParamFile(path, kPracticeFormat, {kPracticeVersion});
  if (!file) return file.error();
  const cv::FileNode root = file->fs.root();
  NodeReader reader(path);
  reader.RejectUnknownKeys(root, "", {"format", "version", "description", "provenance", "topspin_offsets_deg",
                                      "backspin_offsets_deg"});
  PracticePlan p;
  p.top_offsets_deg = reader.Numbers(root, "topspin_offsets_deg", "topspin_offsets_deg", {});
  p.back_offsets_deg = reader.Numbers(root, "backspin_offsets_deg", "backspin_offsets_deg", {});
  if (!reader.ok()) return reader.ToError();
  for (const std::string& problem : p.Validate())
    reader.Fail(problem.substr(0, problem.find(": ")), problem.substr(problem.find(": ") + 2));
  if (!reader.ok()) return reader.ToError();
  return p;
}

Status SavePracticePlan(const std::string& path, const PracticePlan& plan, const std::string& description,
                        const std::string& command, const std::vector<std::string>& input_paths) {
  if (Violations v = plan.Validate(); !v.empty())
    return Error{path + ": refusing to write an invalid practice plan: " + v.front()};
  const Provenance provenance = MakeProvenance(command, input_paths);
  return WriteParamFile(path, kPracticeFormat, kPracticeVersion, [&](cv::FileStorage& fs) {
    fs << "description" << description;
    WriteProvenance(fs, provenance);
    for (auto [key, list] : {std::pair{"topspin_offsets_deg", &plan.top_offsets_deg},
                             {"backspin_offsets_deg", &plan.back_offsets_deg}}) {
      fs << key << "[:";
      for (double v : *list) fs << v;
      fs << "]";
    }
  });
}

}  // namespace spinstrike
