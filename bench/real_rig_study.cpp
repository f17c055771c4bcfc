// The bundled real rig (data/real/lfg-launcher: three free-running cameras, their
// published calibrations, the source's own triangulated flights): a CLI that prints and
// writes the figures of docs/rig.md.
//
//   build/bench/real_rig_study [--logs N] [--refine-logs N] [--out DIR]
//
// The recordings (sorted by name) are split in two: the even positions refine the rig
// (extrinsics + clock offsets, one joint fit), the odd ones are judged, with the published
// rig and with the refined one, for all three cameras and each pair: throws fitted, the
// source's flights recovered (our track within 5 cm median of the source's samples over at
// least half of them, after the best time shift; the share covered is reported), per-camera residuals and offsets, and for three
// cameras leave-one-camera-out. Writes DIR/README.md (default reports/real-rig).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "spinstrike/io.hpp"
#include "spinstrike/params.hpp"
#include "spinstrike/tracks.hpp"

namespace spinstrike {
namespace {
namespace fs = std::filesystem;

struct SourceFlight {
  std::string file;
  std::vector<double> t_ms;
  std::vector<Eigen::Vector3d> p_cm;
};

std::string Fixed(double x, int d) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(d) << x;
  return s.str();
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

Result<std::vector<SourceFlight>> LoadSource(const std::string& dir) {
  auto throws = CsvReader::Open(dir + "/throws.csv", {"source_file", "t_first_ms", "n_points"});
  if (!throws) return throws.error();
  struct T {
    std::string file;
    double t0;
    int n;
  };
  std::vector<T> list;
  while (true) {
    auto more = throws->Next();
    if (!more) return more.error();
    if (!*more) break;
    list.push_back({throws->Text(throws->Column("source_file")), *throws->Number(throws->Column("t_first_ms")),
                    static_cast<int>(*throws->Number(throws->Column("n_points")))});
  }
  auto pos = CsvReader::Open(dir + "/positions.csv", {"t_ms", "x_cm", "y_cm", "z_cm"});
  if (!pos) return pos.error();
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  while (true) {
    auto more = pos->Next();
    if (!more) return more.error();
    if (!*more) break;
    t.push_back(*pos->Number(pos->Column("t_ms")));
    p.emplace_back(*pos->Number(pos->Column("x_cm")), *pos->Number(pos->Column("y_cm")),
                   *pos->Number(pos->Column("z_cm")));
  }
  std::vector<SourceFlight> out;
  for (const T& f : list) {
    const size_t i0 = static_cast<size_t>(std::lower_bound(t.begin(), t.end(), f.t0 - 1e-6) - t.begin());
    SourceFlight s;
    s.file = f.file;
    for (size_t i = i0; i < std::min(t.size(), i0 + static_cast<size_t>(f.n)); ++i) {
      s.t_ms.push_back(t[i]);
      s.p_cm.push_back(p[i]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

// Linear interpolation of samples (sorted by time) at t.
Eigen::Vector3d At(const std::vector<TrackSample>& s, size_t b, size_t e, double t) {
  auto it = std::lower_bound(s.begin() + static_cast<long>(b), s.begin() + static_cast<long>(e), t,
                             [](const TrackSample& x, double v) { return x.t_ms < v; });
  size_t k = static_cast<size_t>(it - s.begin());
  if (k == b) k = b + 1;
  if (k >= e) k = e - 1;
  const double w = (t - s[k - 1].t_ms) / (s[k].t_ms - s[k - 1].t_ms);
  return (1 - w) * s[k - 1].p_cm + w * s[k].p_cm;
}

// A source flight is found when our track runs within this median distance of its samples
// (the refined rig reconstructs the ball a few cm from the source's triangulation, which
// was made with the published extrinsics; the median distance is reported beside).
constexpr double kFoundCm = 5.0;
// ... over at least this share of its samples (a pair of cameras does not see all of a flight
// that three cameras see; the mean share is reported).
constexpr double kMinCover = 0.5;

struct Recovery {
  int flights = 0, recovered = 0;
  std::vector<double> median_cm;  // recovered flights
  std::vector<double> cover;      // share of the source's samples our track spans
  Eigen::Vector3d mean_diff_cm = Eigen::Vector3d::Zero();  // ours - source, over recovered flights' samples
  long diff_n = 0;
};

// Each source flight against our tracks of its recording (a segment of `samples`).
Recovery Compare(const RigTracking& t, const std::vector<SourceFlight>& source) {
  Recovery r;
  for (size_t li = 0; li < t.logs.size(); ++li) {
    const std::string name = fs::path(t.logs[li].file).filename().string();
    const double lo = t.logs[li].start_ms - 100.0, hi = t.logs[li].end_ms + 100.0;
    const auto& s = t.samples;
    const size_t b = static_cast<size_t>(std::lower_bound(s.begin(), s.end(), lo, [](const TrackSample& x, double v) {
                                           return x.t_ms < v;
                                         }) - s.begin());
    const size_t e = static_cast<size_t>(std::lower_bound(s.begin(), s.end(), hi, [](const TrackSample& x, double v) {
                                           return x.t_ms < v;
                                         }) - s.begin());
    std::vector<std::pair<size_t, size_t>> segs;
    for (size_t i = b, start = b; i < e; ++i)
      if (i + 1 == e || s[i + 1].t_ms - s[i].t_ms > 300.0) {
        if (i + 1 - start >= 20) segs.emplace_back(start, i + 1);
        start = i + 1;
      }
    for (const SourceFlight& f : source) {
      if (f.file != name || f.t_ms.size() < 30) continue;
      ++r.flights;
      double best = INFINITY, best_cover = 0, best_any = INFINITY, best_shift = 0;
      size_t best_b = 0, best_e = 0;
      for (auto [sb, se] : segs) {
        std::vector<double> cands;
        for (size_t k = 0; k < f.t_ms.size(); k += std::max<size_t>(1, f.t_ms.size() / 12)) {
          double dmin = INFINITY, tc = 0;
          for (size_t i = sb; i < se; ++i) {
            const double d = (s[i].p_cm - f.p_cm[k]).norm();
            if (d < dmin) {
              dmin = d;
              tc = s[i].t_ms - f.t_ms[k];
            }
          }
          if (dmin < 10.0) cands.push_back(tc);
        }
        for (double c : cands)
          for (double dd = -3.0; dd <= 3.001; dd += 0.25) {
            std::vector<double> d;
            for (size_t k = 0; k < f.t_ms.size(); ++k) {
              const double tt = f.t_ms[k] + c + dd;
              if (tt >= s[sb].t_ms && tt <= s[se - 1].t_ms) d.push_back((At(s, sb, se, tt) - f.p_cm[k]).norm());
            }
            const double cover = static_cast<double>(d.size()) / static_cast<double>(f.t_ms.size());
            if (cover >= 0.3) best_any = std::min(best_any, Quantile(d, 0.5));
            if (cover < kMinCover) continue;
            const double m = Quantile(d, 0.5);
            if (m < best) {
              best = m;
              best_cover = cover;
              best_shift = c + dd;
              best_b = sb;
              best_e = se;
            }
          }
      }
      if (std::getenv("RIG_STUDY_DEBUG") && !(best < kFoundCm))
        std::cerr << "not found: " << name << " flight at " << f.t_ms.front() << " (" << f.t_ms.size()
                  << " samples): best median " << best << " cm (cover " << best_cover << "), " << best_any
                  << " cm at >= 30 % cover, " << segs.size() << " tracks\n";
      if (best < kFoundCm) {
        ++r.recovered;
        r.median_cm.push_back(best);
        r.cover.push_back(best_cover);
        for (size_t k = 0; k < f.t_ms.size(); ++k) {
          const double tt = f.t_ms[k] + best_shift;
          if (tt < s[best_b].t_ms || tt > s[best_e - 1].t_ms) continue;
          r.mean_diff_cm += At(s, best_b, best_e, tt) - f.p_cm[k];
          ++r.diff_n;
        }
      }
    }
  }
  return r;
}

// The robot's causal path on the same recordings (TriangulateCausally, the rig as the fit
// left it: its poses and the median clock offsets), as a RigTracking that Compare reads: each
// log's points on one clock, the logs 2 s apart.
Result<RigTracking> CausalTracks(const std::vector<std::string>& paths, const RigGeometry& rig, const std::vector<int>& set,
                                 CausalTriangulation* summary) {
  auto c = TriangulateCameraLogsCausally(paths, rig, set, RigTriangulationOptions{});
  if (!c) return c.error();
  RigTracking t;
  for (const CausalTriangulation::LogSpan& span : c->logs) {
    LogTracks lt;
    lt.file = span.file;
    lt.start_ms = span.start_ms;
    lt.end_ms = span.end_ms;
    t.logs.push_back(lt);
  }
  for (const RigPoint& p : c->points)
    if (p.ok) t.samples.push_back({p.t_ms, p.world_cm});
  *summary = std::move(*c);
  return t;
}

std::string Mean3(const Recovery& r) {
  if (r.diff_n == 0) return "-";
  const Eigen::Vector3d m = r.mean_diff_cm / static_cast<double>(r.diff_n);
  return Fixed(m.x(), 2) + ", " + Fixed(m.y(), 2) + ", " + Fixed(m.z(), 2);
}

int Main(int argc, char** argv) {
  std::string data = std::string(SPINSTRIKE_SOURCE_DIR) + "/data/real/lfg-launcher";
  std::string rig_path = std::string(SPINSTRIKE_SOURCE_DIR) + "/configs/rig-lfg.yml";
  std::string out_dir = std::string(SPINSTRIKE_SOURCE_DIR) + "/reports/real-rig";
  int max_logs = 1000, refine_logs = 8;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--logs") max_logs = std::stoi(v);
    else if (a == "--refine-logs") refine_logs = std::stoi(v);
    else if (a == "--out") out_dir = v;
    else if (a == "--data") data = v;
    else if (a == "--rig") rig_path = v;
    else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  auto rig = LoadRig(rig_path);
  if (!rig) {
    std::cerr << rig.error().message << "\n";
    return 1;
  }
  auto source = LoadSource(data);
  if (!source) {
    std::cerr << source.error().message << "\n";
    return 1;
  }
  std::vector<std::string> all;
  for (const auto& e : fs::directory_iterator(data + "/camera-detections")) all.push_back(e.path().string());
  std::sort(all.begin(), all.end());
  if (static_cast<int>(all.size()) > max_logs) all.resize(static_cast<size_t>(max_logs));
  std::vector<std::string> half_a, half_b;
  for (size_t i = 0; i < all.size(); ++i) (i % 2 == 0 ? half_a : half_b).push_back(all[i]);

  std::ostringstream md;
  md << "# The real rig: three free-running cameras (data/real/lfg-launcher)\n\n"
     << "Written by `build/bench/real_rig_study` (bench/real_rig_study.cpp; docs/rig.md). " << all.size()
     << " recordings sorted by name: the " << half_a.size() << " at even positions refine the rig, the "
     << half_b.size() << " at odd positions are judged. Recovered: the source's own triangulated flight is within "
     << "5 cm (median) of our track over at least half of its samples, after the best time shift; the median distance of the "
     << "recovered flights to the source's samples is given beside (the source's own scatter is 0.5-1 cm). "
     << "Rows `causal`: the same recordings through the runtime's causal triangulation (Controller::UpdateCamera's "
     << "RigTriangulator, 60 points per second), with the rig as the fit row above left it (poses, median clock offsets). "
     << "Left out: the tracks of the two other cameras against the third's detections where the two triangulate the "
     << "ball (each has a detection at most 15 ms before and after the frame); 'whole span' also counts the frames "
     << "where one camera alone sees the ball and the track is the flight model's extrapolation.\n\n";

  // The refinement: one joint fit of the first refine_logs of half A (spread over it).
  RigTrackingOptions ro;
  ro.refine_rig = true;
  ro.refine_logs = refine_logs;
  std::vector<std::string> refine_paths;
  for (int k = 0; k < std::min<int>(refine_logs, static_cast<int>(half_a.size())); ++k)
    refine_paths.push_back(half_a[static_cast<size_t>((2 * k + 1) * static_cast<int>(half_a.size()) / (2 * refine_logs))]);
  std::cerr << "refining the rig on " << refine_paths.size() << " recordings...\n";
  auto refined = TrackCameraLogs(refine_paths, rig->rig, ro);
  if (!refined) {
    std::cerr << refined.error().message << "\n";
    return 1;
  }
  md << "## The rig refined from the ball tracks\n\nOne joint fit of " << refine_paths.size()
     << " recordings (extrinsics: each camera turned about its centre and moved, the sums of the turns and moves held at zero so the "
        "published world frame stays, a prior of 0.2 deg / 0.5 cm per camera; "
        "clock offsets against the first camera; each lens's focal length, principal point, k1 and k2 with priors of "
        "0.5 %, 5 px, 0.05), "
     << Fixed(refined->refinement.seconds, 1)
     << " s.\n\n| camera | rotation change deg | centre moved cm | clock offset ms | focal change % | principal point change px | k1, k2 change |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (size_t c = 0; c < rig->rig.cameras.size(); ++c) {
    const std::array<double, 5>& l = refined->refinement.lens_change[c];
    md << "| " << rig->rig.cameras[c].name << " | " << Fixed(refined->refinement.pose_change_deg[c], 3) << " | "
       << Fixed(refined->refinement.pose_change_cm[c], 2) << " | "
       << Fixed(refined->refinement.time_offset_ms[c], 2) << " | " << Fixed(100.0 * l[0], 3) << " | " << Fixed(l[1], 2)
       << ", " << Fixed(l[2], 2) << " | " << Fixed(l[3], 4) << ", " << Fixed(l[4], 4) << " |\n";
  }
  RigGeometry refined_rig = refined->refinement.rig;

  md << "\n## Judged recordings: flights recovered, residuals, offsets\n\n"
     << "Offsets: the median over the recordings of each one's own estimate (first camera of the set fixed). "
        "Residual: median over throws of the per-throw median pixel distance of a camera's inlier detections.\n\n"
     << "| rig | cameras | throws fitted | source flights | recovered | covered | median distance cm | p90 cm | mean ours - source x, y, z cm | residual px "
        "(per camera) | offsets ms | left out median px | left out p90 px | left out, whole span px | s |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const std::vector<std::vector<int>> sets = {{0, 1, 2}, {0, 1}, {0, 2}, {1, 2}};
  std::map<std::string, long long> anomalies;
  for (const auto& [rig_name, r] : {std::pair{"published", rig->rig}, std::pair{"refined", refined_rig}}) {
    for (const std::vector<int>& set : sets) {
      RigTrackingOptions o;
      o.track.cameras = set;
      o.leave_one_camera_out = set.size() == 3;
      std::string names;
      for (int c : set) names += (names.empty() ? "" : " + ") + r.cameras[static_cast<size_t>(c)].name;
      std::cerr << rig_name << " rig, " << names << "...\n";
      auto t = TrackCameraLogs(half_b, r, o);
      if (!t) {
        std::cerr << t.error().message << "\n";
        return 1;
      }
      anomalies = t->anomalies;
      const Recovery rec = Compare(*t, *source);
      std::string res, off, loo, loo90, span;
      for (int c : set) {
        const size_t i = static_cast<size_t>(c);
        res += (res.empty() ? "" : " / ") + Fixed(t->median_residual_px[i], 2);
        off += (off.empty() ? "" : " / ") + Fixed(t->rig.cameras[i].time_offset_ms, 2);
        loo += (loo.empty() ? "" : " / ") + Fixed(t->loo_median_px[i], 2);
        loo90 += (loo90.empty() ? "" : " / ") + Fixed(t->loo_p90_px[i], 2);
        span += (span.empty() ? "" : " / ") + Fixed(t->loo_span_median_px[i], 2);
      }
      md << "| " << rig_name << " | " << names << " | " << t->tracks << " | " << rec.flights << " | " << rec.recovered
         << " (" << Fixed(100.0 * rec.recovered / std::max(1, rec.flights), 1) << " %) | "
         << Fixed(100.0 * Quantile(rec.cover, 0.5), 0) << " % | "
         << Fixed(Quantile(rec.median_cm, 0.5), 2) << " | " << Fixed(Quantile(rec.median_cm, 0.9), 2) << " | "
         << Mean3(rec) << " | " << res
         << " | " << off << " | " << (set.size() == 3 ? loo : "-") << " | " << (set.size() == 3 ? loo90 : "-")
         << " | " << (set.size() == 3 ? span : "-") << " | " << Fixed(t->seconds, 0) << " |\n";
      std::cout << rig_name << " " << names << ": " << t->tracks << " throws, recovered " << rec.recovered << "/"
                << rec.flights << ", median " << Fixed(Quantile(rec.median_cm, 0.5), 2) << " cm; residual " << res
                << " px; offsets " << off << " ms; left out " << loo << " px" << std::endl;
      // The same cameras through the runtime's causal triangulation, with the rig as fitted.
      CausalTriangulation summary;
      auto causal = CausalTracks(half_b, t->rig, set, &summary);
      if (!causal) {
        std::cerr << causal.error().message << "\n";
        return 1;
      }
      const Recovery crec = Compare(*causal, *source);
      md << "| " << rig_name << ", causal | " << names << " | - | " << crec.flights << " | " << crec.recovered << " ("
         << Fixed(100.0 * crec.recovered / std::max(1, crec.flights), 1) << " %) | "
         << Fixed(100.0 * Quantile(crec.cover, 0.5), 0) << " % | " << Fixed(Quantile(crec.median_cm, 0.5), 2) << " | "
         << Fixed(Quantile(crec.median_cm, 0.9), 2) << " | " << Mean3(crec) << " | - | (as fitted) | - | - | - | 0 |\n";
      std::cout << rig_name << " causal " << names << ": recovered " << crec.recovered << "/" << crec.flights << ", median "
                << Fixed(Quantile(crec.median_cm, 0.5), 2) << " cm; " << summary.BriefReport() << std::endl;
    }
  }
  md << "\n## Data-level anomalies in the judged recordings\n\n";
  if (anomalies.empty()) md << "None: every row was a finite detection of a rig camera inside its image.\n";
  for (const auto& [k, n] : anomalies) md << "- " << k << ": " << n << "\n";
  if (Status st = EnsureDirectory(out_dir); !st) {
    std::cerr << st.error().message << "\n";
    return 1;
  }
  if (Status st = WriteFileAtomically(out_dir + "/README.md", md.str()); !st) {
    std::cerr << st.error().message << "\n";
    return 1;
  }
  std::cout << "wrote " << out_dir << "/README.md\n";
  return 0;
}

}  // namespace
}  // namespace spinstrike

int main(int argc, char** argv) { return spinstrike::Main(argc, argv); }
