// The truth files of a simulation run: their columns (RunSimulation writes them with these)
// and their one reader.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "spinstrike/sim.hpp"

namespace spinstrike {

const std::vector<std::string>& TruthColumns() {
  static const std::vector<std::string> cols = {
      "throw",       "spin",         "launch_deg",   "speed_cm_s",   "azimuth_deg",  "spin_rev_s",   "t_launch_ms",
      "x0_cm",       "y0_cm",        "z0_cm",        "vx0_cm_s",     "vy0_cm_s",     "vz0_cm_s",     "wx0_rad_s",
      "wy0_rad_s",   "wz0_rad_s",    "t_bounce_ms",  "bounce_x_cm",  "bounce_y_cm",  "bounce_rolling", "x_hit",
      "z_hit",       "t_hit_abs_ms", "vx_hit_cm_s",  "vy_hit_cm_s",  "vz_hit_cm_s",  "wx_hit_rad_s", "wy_hit_rad_s",
      "wz_hit_rad_s", "first_frame", "last_frame",   "visible_frames", "k_drag_per_m", "k_magnus_per_rad",
      "restitution", "friction"};
  return cols;
}

const std::vector<std::string>& TruthFrameColumns() {
  static const std::vector<std::string> cols = {"frame",   "t_ms",    "throw", "x_cm", "y_cm", "z_cm",
                                                "vx_cm_s", "vy_cm_s", "vz_cm_s", "lu", "lv",   "lr",
                                                "ru",      "rv",      "rr",    "after_bounce"};
  return cols;
}

const std::vector<std::string>& CameraTruthColumns() {
  static const std::vector<std::string> cols = {"camera", "fps", "time_offset_ms", "jitter_ms", "phase_ms",
                                                "frames", "ball_frames", "detections", "false_detections"};
  return cols;
}

const std::vector<std::string>& CameraTruthPositionColumns() {
  static const std::vector<std::string> cols = {"camera", "frame", "t_true_ms", "t_ms", "throw", "x_cm",
                                                "y_cm",   "z_cm",  "u",         "v",    "r"};
  return cols;
}

namespace {

// Reads the finite numbers of `names` from the current row, in order.
Status Numbers(const CsvReader& csv, const std::vector<std::string>& names, std::vector<double>* out) {
  out->clear();
  for (const auto& name : names) {
    auto v = csv.FiniteNumber(csv.Column(name));
    if (!v) return v.error();
    out->push_back(*v);
  }
  return Status::Ok();
}

std::string At(const CsvReader& csv, const std::string& column) {
  return csv.file() + ":" + std::to_string(csv.line()) + ": column '" + column + "': ";
}

Status Flag(const CsvReader& csv, const std::string& column, double v, bool* flag) {
  if (v != 0.0 && v != 1.0) return Error{At(csv, column) + "expected 0 or 1, got '" + csv.Text(csv.Column(column)) + "'"};
  *flag = v == 1.0;
  return Status::Ok();
}

Status Integer(const CsvReader& csv, const std::string& column, double v, long long lo, long long* out) {
  if (v != static_cast<double>(static_cast<long long>(v)) || v < static_cast<double>(lo))
    return Error{At(csv, column) + "expected an integer >= " + std::to_string(lo) + ", got '" +
                 csv.Text(csv.Column(column)) + "'"};
  *out = static_cast<long long>(v);
  return Status::Ok();
}

Status CameraName(const CsvReader& csv, std::string* name) {
  *name = csv.Text(csv.Column("camera"));
  if (name->empty()) return Error{At(csv, "camera") + "empty camera name"};
  return Status::Ok();
}

}  // namespace

Result<std::vector<CameraTruth>> ReadCameraTruthCsv(const std::string& path) {
  const std::vector<std::string>& cols = CameraTruthColumns();
  auto csv = CsvReader::Open(path, cols);
  if (!csv) return csv.error();
  const std::vector<std::string> numeric(cols.begin() + 1, cols.end());
  std::vector<CameraTruth> out;
  std::set<std::string> names;
  std::vector<double> v;
  while (true) {
    auto more = csv->Next();
    if (!more) return more.error();
    if (!*more) break;
    CameraTruth c;
    if (Status s = CameraName(*csv, &c.camera); !s) return s.error();
    if (!names.insert(c.camera).second) return Error{At(*csv, "camera") + "camera '" + c.camera + "' appears twice"};
    if (Status s = Numbers(*csv, numeric, &v); !s) return s.error();
    c.fps = v[0];
    c.time_offset_ms = v[1];
    c.jitter_ms = v[2];
    c.phase_ms = v[3];
    long long* counts[] = {&c.frames, &c.ball_frames, &c.detections, &c.false_detections};
    for (size_t k = 0; k < 4; ++k)
      if (Status s = Integer(*csv, numeric[4 + k], v[4 + k], 0, counts[k]); !s) return s.error();
    out.push_back(c);
  }
  if (out.empty()) return Error{path + ": no cameras"};
  return out;
}

Result<std::vector<CameraTruthPosition>> ReadCameraTruthPositionsCsv(const std::string& path) {
  const std::vector<std::string>& cols = CameraTruthPositionColumns();
  auto csv = CsvReader::Open(path, cols);
  if (!csv) return csv.error();
  const std::vector<std::string> finite = {"frame", "t_true_ms", "t_ms", "throw", "x_cm", "y_cm", "z_cm"};
  std::vector<CameraTruthPosition> out;
  std::vector<double> v;
  while (true) {
    auto more = csv->Next();
    if (!more) return more.error();
    if (!*more) break;
    CameraTruthPosition p;
    if (Status s = CameraName(*csv, &p.camera); !s) return s.error();
    if (Status s = Numbers(*csv, finite, &v); !s) return s.error();
    long long id = 0;
    if (Status s = Integer(*csv, "frame", v[0], 0, &p.frame); !s) return s.error();
    if (Status s = Integer(*csv, "throw", v[3], 1, &id); !s) return s.error();
    p.throw_id = static_cast<int>(id);
    p.t_true_ms = v[1];
    p.t_ms = v[2];
    p.p_cm = {v[4], v[5], v[6]};
    for (int k = 0; k < 3; ++k) {
      const char* name = k == 0 ? "u" : k == 1 ? "v" : "r";
      auto n = csv->Number(csv->Column(name));  // empty: not in the image
      if (!n) return n.error();
      if (std::isinf(*n)) return Error{At(*csv, name) + "expected a finite number or an empty field"};
      p.uvr_px[k] = *n;
    }
    out.push_back(p);
  }
  return out;
}

Result<std::vector<TruthThrow>> ReadTruthCsv(const std::string& path) {
  const std::vector<std::string>& cols = TruthColumns();
  auto csv = CsvReader::Open(path, cols);
  if (!csv) return csv.error();
  std::vector<std::string> numeric;
  for (const auto& c : cols)
    if (c != "spin") numeric.push_back(c);
  std::vector<TruthThrow> out;
  std::set<int> ids;
  std::vector<double> v;
  while (true) {
    auto more = csv->Next();
    if (!more) return more.error();
    if (!*more) break;
    if (Status s = Numbers(*csv, numeric, &v); !s) return s.error();
    auto get = [&](const char* name) {
      return v[static_cast<size_t>(std::find(numeric.begin(), numeric.end(), name) - numeric.begin())];
    };
    TruthThrow t;
    long long id = 0, first = 0, last = 0, visible = 0;
    if (Status s = Integer(*csv, "throw", get("throw"), 1, &id); !s) return s.error();
    if (Status s = Integer(*csv, "first_frame", get("first_frame"), 0, &first); !s) return s.error();
    if (Status s = Integer(*csv, "last_frame", get("last_frame"), first, &last); !s) return s.error();
    if (Status s = Integer(*csv, "visible_frames", get("visible_frames"), 0, &visible); !s) return s.error();
    if (!ids.insert(static_cast<int>(id)).second) return Error{At(*csv, "throw") + "duplicate throw " + std::to_string(id)};
    t.throw_id = static_cast<int>(id);
    if (!SpinClassFromString(csv->Text(csv->Column("spin")), &t.spin))
      return Error{At(*csv, "spin") + "expected top, back or none, got '" + csv->Text(csv->Column("spin")) + "'"};
    t.launch_deg = get("launch_deg");
    t.speed_cm_s = get("speed_cm_s");
    t.azimuth_deg = get("azimuth_deg");
    t.spin_rev_s = get("spin_rev_s");
    t.t_launch_ms = get("t_launch_ms");
    t.p0_cm = {get("x0_cm"), get("y0_cm"), get("z0_cm")};
    t.v0_cm_s = {get("vx0_cm_s"), get("vy0_cm_s"), get("vz0_cm_s")};
    t.w0_rad_s = {get("wx0_rad_s"), get("wy0_rad_s"), get("wz0_rad_s")};
    t.t_bounce_ms = get("t_bounce_ms");
    t.bounce_x_cm = get("bounce_x_cm");
    t.bounce_y_cm = get("bounce_y_cm");
    if (Status s = Flag(*csv, "bounce_rolling", get("bounce_rolling"), &t.bounce_rolling); !s) return s.error();
    t.x_hit = get("x_hit");
    t.z_hit = get("z_hit");
    t.t_hit_abs_ms = get("t_hit_abs_ms");
    t.v_hit_cm_s = {get("vx_hit_cm_s"), get("vy_hit_cm_s"), get("vz_hit_cm_s")};
    t.w_hit_rad_s = {get("wx_hit_rad_s"), get("wy_hit_rad_s"), get("wz_hit_rad_s")};
    t.first_frame = first;
    t.last_frame = last;
    t.visible_frames = static_cast<int>(visible);
    t.k_drag_per_m = get("k_drag_per_m");
    t.k_magnus_per_rad = get("k_magnus_per_rad");
    t.restitution = get("restitution");
    t.friction = get("friction");
    out.push_back(t);
  }
  if (out.empty()) return Error{path + ": no throws"};
  return out;
}

Result<std::vector<TruthFrame>> ReadTruthFramesCsv(const std::string& path) {
  const std::vector<std::string> need = {"frame",   "t_ms",    "throw",   "x_cm",        "y_cm", "z_cm",
                                         "vx_cm_s", "vy_cm_s", "vz_cm_s", "after_bounce"};
  auto csv = CsvReader::Open(path, need);
  if (!csv) return csv.error();
  std::vector<TruthFrame> out;
  std::vector<double> v;
  while (true) {
    auto more = csv->Next();
    if (!more) return more.error();
    if (!*more) break;
    if (Status s = Numbers(*csv, need, &v); !s) return s.error();
    TruthFrame f;
    long long id = 0;
    if (Status s = Integer(*csv, "frame", v[0], 0, &f.frame); !s) return s.error();
    if (Status s = Integer(*csv, "throw", v[2], 1, &id); !s) return s.error();
    f.throw_id = static_cast<int>(id);
    f.t_ms = v[1];
    f.p_cm = {v[3], v[4], v[5]};
    f.v_cm_s = {v[6], v[7], v[8]};
    if (Status s = Flag(*csv, "after_bounce", v[9], &f.after_bounce); !s) return s.error();
    out.push_back(f);
  }
  if (out.empty()) return Error{path + ": no frames"};
  return out;
}

const TruthThrow* SimTruth::ThrowAtFrame(long long frame) const {
  auto it = std::upper_bound(throws.begin(), throws.end(), frame,
                             [](long long f, const TruthThrow& t) { return f < t.first_frame; });
  if (it == throws.begin()) return nullptr;
  --it;
  return frame <= it->last_frame ? &*it : nullptr;
}

std::vector<const TruthFrame*> SimTruth::FramesOf(int throw_id) const {
  std::vector<const TruthFrame*> out;
  auto t = std::find_if(throws.begin(), throws.end(), [throw_id](const TruthThrow& x) { return x.throw_id == throw_id; });
  if (t == throws.end()) return out;
  auto it = std::lower_bound(frames.begin(), frames.end(), t->first_frame,
                             [](const TruthFrame& f, long long frame) { return f.frame < frame; });
  for (; it != frames.end() && it->frame <= t->last_frame; ++it)
    if (it->throw_id == throw_id) out.push_back(&*it);
  return out;
}

Result<SimTruth> ReadSimTruth(const std::string& path, bool with_frames) {
  namespace fs = std::filesystem;
  std::error_code ec;
  SimTruth truth;
  const bool dir = fs::is_directory(path, ec);
  truth.truth_path = dir ? JoinPath(path, "truth.csv") : path;
  auto throws = ReadTruthCsv(truth.truth_path);
  if (!throws) return throws.error();
  truth.throws = std::move(*throws);
  std::stable_sort(truth.throws.begin(), truth.throws.end(),
                   [](const TruthThrow& a, const TruthThrow& b) { return a.first_frame < b.first_frame; });
  for (size_t i = 1; i < truth.throws.size(); ++i)
    if (truth.throws[i].first_frame <= truth.throws[i - 1].last_frame)
      return Error{truth.truth_path + ": throws " + std::to_string(truth.throws[i - 1].throw_id) + " and " +
                   std::to_string(truth.throws[i].throw_id) + ": their frames (first_frame..last_frame) overlap"};
  if (!with_frames) return truth;
  const std::string folder = dir ? path : fs::path(path).parent_path().string();
  truth.frames_path = JoinPath(folder.empty() ? "." : folder, "truth_frames.csv");
  auto frames = ReadTruthFramesCsv(truth.frames_path);
  if (!frames) return frames.error();
  truth.frames = std::move(*frames);
  std::stable_sort(truth.frames.begin(), truth.frames.end(),
                   [](const TruthFrame& a, const TruthFrame& b) { return a.frame < b.frame; });
  for (const TruthFrame& f : truth.frames) {
    const TruthThrow* t = truth.ThrowAtFrame(f.frame);
    if (t == nullptr || t->throw_id != f.throw_id)
      return Error{truth.frames_path + ": frame " + std::to_string(f.frame) + ": throw " + std::to_string(f.throw_id) +
                   " is not the throw " + truth.truth_path + " has in flight at that frame"};
  }
  return truth;
}

}  // namespace spinstrike
