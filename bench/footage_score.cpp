// Scores the ball detector on footage_testset's footage (issue "The ball detector on footage
// it was not made for"): the detections extract-dataset wrote for the video against the
// footage's truth, per ball colour and true radius, as Markdown on stdout.
//
//   build/bench/footage_score --truth DIR/truth.csv --detections det.csv
//                             [--truth-dataset a.csv --dataset b.csv] [--title TEXT]
//                             [--video DIR [--detector detector.yml]] [--summary FILE]
//                             [--min-contrast N]
//
// --video DIR first writes det.csv itself: the detections of extract-dataset's own video
// path (OpenStereoVideo of spinstrike/dataset.hpp on DIR/left, DIR/right, DIR/timestamps.csv,
// teed as --detections-out tees them), for footage on which extract-dataset keeps no throw
// and so writes no --detections-out.
// det.csv: the detections CSV as `extract-dataset --detections-out` writes it
// (frame,t_ms,lu,lv,lr,ru,rv,rr; raw pixels, empty = no ball), matched to truth.csv by frame.
// Per camera image:
//  - an image whose truth has the ball fully visible (l_visible / r_visible = 1) is scored:
//    found (a detection), within 1 px (|detection - true mid-exposure centre| <= 1 px), and
//    the median and 90th percentile of the centre error over the found ones; rows by ball
//    colour and true radius (4-6, 6-9, 9-12 px; < 4 and > 12 only when present);
//  - an image whose truth has no ball (empty u) counts a false detection when anything was
//    detected;
//  - an image with the ball partly outside the frame is not scored (counted).
// With truth.csv's l_contrast / r_contrast (footage_testset: grey levels the ball stands out
// from the image without it; absent in old footage, then all of this is left out): the rows
// "all, contrast >= N" per ball colour and overall give the same figures restricted to the
// visible images whose contrast is >= N (--min-contrast, default 20), and a line says how many
// visible images have a lower contrast (e.g. a white ball lit from behind over the dark table:
// undetectable by any method) and how many of those were found anyway.
// A truth frame missing from det.csv (the extraction stopped early) counts as not detected.
// With --truth-dataset (extract-dataset --detections DIR/truth-detections.csv) and --dataset
// (extract-dataset on the video): each dataset row is assigned to the footage throw whose
// frames hold its t11_ms (the datasets' t11_ms is on the timestamps' clock), and the table
// says how many throws each kept, how many both kept, and for those the spin class agreement
// and the median |difference| of the labels x_hit, z_hit (cm) and t11_ms. --dataset none:
// extract-dataset kept no throw from the video.
// --summary FILE appends one tab-separated line for the run to FILE (no header; for scripts
// that tabulate several runs, e.g. scripts/detector-footage.sh --compare), fields:
//   title (--title; tabs and newlines become spaces), images with the ball fully visible, found,
//   within 1 px, median error (px; empty: none found), false detections, ball-free images,
//   throws kept from the video, throws kept by the truth (both empty without --truth-dataset),
//   images with the ball fully visible and contrast >= --min-contrast, found, within 1 px (all
//   three empty when truth.csv has no contrast column; before the errors so that the errors
//   stay the last field, as scripts read them),
//   the centre errors of the found images (px, %.3f, comma-separated, in truth frame order;
//   empty: none found) so that a median over several runs can be taken.
// The line is written only when the run succeeds.
// Exit 2 on bad arguments, 1 on an unreadable or malformed file (one line naming it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "spinstrike/dataset.hpp"
#include "spinstrike/io.hpp"
#include "spinstrike/vision.hpp"

namespace spinstrike {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct CamTruth {
  double u = kNaN, v = kNaN, r = kNaN, contrast = kNaN;
  bool visible = false;
};
struct TruthFrame {
  double t_ms = 0;
  int throw_id = 0;
  std::string ball;
  CamTruth cam[2];
};
struct DetFrame {
  double u[2] = {kNaN, kNaN}, v[2] = {kNaN, kNaN};
};

// Reads numbers of the named columns of every row; text columns via `texts`.
// *has_contrast: truth.csv has l_contrast and r_contrast (footage_testset's newer footage).
Result<std::map<long long, TruthFrame>> ReadTruth(const std::string& path, bool* has_contrast) {
  auto r = CsvReader::Open(path, {"frame", "t_ms", "throw", "ball", "lu", "lv", "lr", "l_visible", "ru", "rv", "rr", "r_visible"});
  if (!r) return r.error();
  *has_contrast = r->Has("l_contrast") && r->Has("r_contrast");
  const int ccol[2] = {r->Column("l_contrast"), r->Column("r_contrast")};
  std::map<long long, TruthFrame> out;
  const char* cols[2][4] = {{"lu", "lv", "lr", "l_visible"}, {"ru", "rv", "rr", "r_visible"}};
  while (true) {
    auto more = r->Next();
    if (!more) return more.error();
    if (!*more) break;
    auto frame = r->FiniteNumber(r->Column("frame"));
    auto t = r->FiniteNumber(r->Column("t_ms"));
    auto th = r->FiniteNumber(r->Column("throw"));
    if (!frame) return frame.error();
    if (!t) return t.error();
    if (!th) return th.error();
    TruthFrame f;
    f.t_ms = *t;
    f.throw_id = static_cast<int>(*th);
    f.ball = r->Text(r->Column("ball"));
    for (int c = 0; c < 2; ++c) {
      double x[4];
      for (int k = 0; k < 4; ++k) {
        auto n = r->Number(r->Column(cols[c][k]));
        if (!n) return n.error();
        x[k] = *n;
      }
      f.cam[c] = {x[0], x[1], x[2], kNaN, x[3] == 1.0};
      if (*has_contrast) {
        auto n = r->Number(ccol[c]);
        if (!n) return n.error();
        f.cam[c].contrast = *n;
      }
    }
    out[static_cast<long long>(*frame)] = f;
  }
  if (out.empty()) return Error{path + ": no frames"};
  return out;
}

Result<std::map<long long, DetFrame>> ReadDetections(const std::string& path) {
  auto r = CsvReader::Open(path, {"frame", "lu", "lv", "ru", "rv"});
  if (!r) return r.error();
  std::map<long long, DetFrame> out;
  const int cu[2] = {r->Column("lu"), r->Column("ru")}, cv[2] = {r->Column("lv"), r->Column("rv")};
  while (true) {
    auto more = r->Next();
    if (!more) return more.error();
    if (!*more) break;
    auto frame = r->FiniteNumber(r->Column("frame"));
    if (!frame) return frame.error();
    DetFrame d;
    for (int c = 0; c < 2; ++c) {
      auto u = r->Number(cu[c]);
      auto v = r->Number(cv[c]);
      if (!u) return u.error();
      if (!v) return v.error();
      d.u[c] = *u;
      d.v[c] = *v;
    }
    out[static_cast<long long>(*frame)] = d;
  }
  return out;
}

// One dataset row: what the comparison needs.
struct DatasetRow {
  std::string spin;
  double t11_ms = 0, x_hit = 0, z_hit = 0;
};
Result<std::vector<DatasetRow>> ReadDatasetRows(const std::string& path) {
  auto r = CsvReader::Open(path, {"throw", "spin", "t11_ms", "x_hit", "z_hit"});
  if (!r) return r.error();
  std::vector<DatasetRow> out;
  while (true) {
    auto more = r->Next();
    if (!more) return more.error();
    if (!*more) break;
    DatasetRow d;
    d.spin = r->Text(r->Column("spin"));
    auto t = r->FiniteNumber(r->Column("t11_ms"));
    auto x = r->Number(r->Column("x_hit"));
    auto z = r->Number(r->Column("z_hit"));
    if (!t) return t.error();
    if (!x) return x.error();
    if (!z) return z.error();
    d.t11_ms = *t;
    d.x_hit = *x;
    d.z_hit = *z;
    out.push_back(d);
  }
  return out;
}

// A row of the table: the images scored and the centre errors of the found ones.
struct Cell {
  int images = 0, found = 0, within_1px = 0;
  std::vector<double> err;
};

double Quantile(std::vector<double> v, double p) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::lround(p * static_cast<double>(v.size() - 1)))];
}

std::string Pct(int n, int of) {
  char buf[48];
  if (of == 0) return "-";
  std::snprintf(buf, sizeof buf, "%d (%.1f %%)", n, 100.0 * n / of);
  return buf;
}
std::string Num(double x, const char* fmt = "%.2f") {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

// Runs extract-dataset's video detection path over the footage in dir and writes its
// detections CSV to out_path.
Status DetectFootage(const std::string& dir, const std::string& detector_path, const std::string& out_path) {
  StereoVideoOptions o;
  o.left = JoinPath(dir, "left");
  o.right = JoinPath(dir, "right");
  o.timestamps = JoinPath(dir, "timestamps.csv");  // mid-exposure: exposure_ms stays 0
  if (!detector_path.empty()) {
    auto d = LoadDetectorOptions(detector_path);
    if (!d) return d.error();
    o.detector = *d;
  }
  auto video = OpenStereoVideo(o);
  if (!video) return video.error();
  auto tee = TeeDetections(std::move(*video), out_path);
  if (!tee) return tee.error();
  DetectionFrame f;
  while (true) {
    auto more = tee->provider(&f);
    if (!more) return more.error();
    if (!*more) break;
  }
  return tee->commit();
}

const char* kUsage =
    "usage: footage_score --truth DIR/truth.csv --detections det.csv [--truth-dataset a.csv --dataset b.csv] [--title TEXT]"
    " [--video DIR [--detector detector.yml]] [--summary FILE] [--min-contrast N (20)]";

int Run(int argc, char** argv) {
  std::string truth_path, det_path, truth_ds, video_ds, title, video_dir, detector_path, summary_path;
  double min_contrast = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "footage_score: " << (f == "-h" || f == "--help" ? kUsage : f + ": expected a value") << "\n";
      return 2;
    }
    const std::string v = argv[++i];
    if (f == "--truth") truth_path = v;
    else if (f == "--detections") det_path = v;
    else if (f == "--truth-dataset") truth_ds = v;
    else if (f == "--dataset") video_ds = v;
    else if (f == "--title") title = v;
    else if (f == "--video") video_dir = v;
    else if (f == "--detector") detector_path = v;
    else if (f == "--summary") summary_path = v;
    else if (f == "--min-contrast") {
      char* end = nullptr;
      min_contrast = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(min_contrast) || min_contrast < 0) {
        std::cerr << "footage_score: --min-contrast: expected a number >= 0 (grey levels), got '" << v << "'\n";
        return 2;
      }
    }
    else {
      std::cerr << "footage_score: unknown argument '" << f << "' (" << kUsage << ")\n";
      return 2;
    }
  }
  if (truth_path.empty() || det_path.empty()) {
    std::cerr << "footage_score: --truth and --detections are required (" << kUsage << ")\n";
    return 2;
  }
  if (truth_ds.empty() != video_ds.empty()) {
    std::cerr << "footage_score: --truth-dataset and --dataset go together\n";
    return 2;
  }
  if (!detector_path.empty() && video_dir.empty()) {
    std::cerr << "footage_score: --detector needs --video\n";
    return 2;
  }
  if (!video_dir.empty())
    if (Status st = DetectFootage(video_dir, detector_path, det_path); !st) {
      std::cerr << "footage_score: " << st.error().message << "\n";
      return 1;
    }
  bool has_contrast = false;
  auto truth = ReadTruth(truth_path, &has_contrast);
  if (!truth) {
    std::cerr << "footage_score: " << truth.error().message << "\n";
    return 1;
  }
  auto dets = ReadDetections(det_path);
  if (!dets) {
    std::cerr << "footage_score: " << dets.error().message << "\n";
    return 1;
  }

  // Rows: per ball colour and radius bin, then per colour, then all.
  auto bin = [](double r) -> std::string {
    if (r < 4) return "< 4";
    if (r < 6) return "4-6";
    if (r < 9) return "6-9";
    if (r <= 12) return "9-12";
    return "> 12";
  };
  std::map<std::pair<std::string, std::string>, Cell> cells;
  std::set<std::string> balls;
  Cell all;
  // Contrast: per colour and all, the visible images with contrast >= min_contrast; and the
  // visible ones below it (found of them).
  std::map<std::string, Cell> contrast_cells;
  Cell contrast_all;
  int low_contrast = 0, low_found = 0;
  int ball_free = 0, false_det = 0, partial = 0, missing_rows = 0;
  for (const auto& [frame, t] : *truth) {
    const auto d = dets->find(frame);
    if (d == dets->end()) ++missing_rows;
    for (int c = 0; c < 2; ++c) {
      const CamTruth& ct = t.cam[c];
      const bool detected = d != dets->end() && std::isfinite(d->second.u[c]) && std::isfinite(d->second.v[c]);
      if (!std::isfinite(ct.u)) {
        ++ball_free;
        false_det += detected;
        continue;
      }
      if (!ct.visible) {
        ++partial;
        continue;
      }
      balls.insert(t.ball);
      std::vector<Cell*> into = {&cells[{t.ball, bin(ct.r)}], &cells[{t.ball, "all"}], &all};
      if (has_contrast) {
        if (ct.contrast >= min_contrast) {
          into.push_back(&contrast_cells[t.ball]);
          into.push_back(&contrast_all);
        } else {
          ++low_contrast;
          low_found += detected;
        }
      }
      for (Cell* cell : into) {
        ++cell->images;
        if (!detected) continue;
        ++cell->found;
        const double e = std::hypot(d->second.u[c] - ct.u, d->second.v[c] - ct.v);
        cell->err.push_back(e);
        cell->within_1px += e <= 1.0;
      }
    }
  }

  std::printf("%s%s\n\n", title.empty() ? "" : "#### ", title.empty() ? ("Detector on " + truth_path).c_str() : title.c_str());
  std::printf("| ball | true radius (px) | images, ball fully visible | found (any detection) | within 1 px | median error (px) | p90 error (px) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  auto row = [](const std::string& ball, const std::string& radius, const Cell& c) {
    std::printf("| %s | %s | %d | %s | %s | %s | %s |\n", ball.c_str(), radius.c_str(), c.images,
                Pct(c.found, c.images).c_str(), Pct(c.within_1px, c.images).c_str(), Num(Quantile(c.err, 0.5)).c_str(),
                Num(Quantile(c.err, 0.9)).c_str());
  };
  // orange and white first (always, even when absent), then any other ball names.
  std::vector<std::string> order = {"orange", "white"};
  for (const std::string& b : balls)
    if (b != "orange" && b != "white") order.push_back(b);
  for (const std::string& b : order) {
    for (const char* r : {"< 4", "4-6", "6-9", "9-12", "> 12"}) {
      const auto it = cells.find({b, r});
      const bool always = std::string(r) != "< 4" && std::string(r) != "> 12";
      if (it != cells.end()) row(b, r, it->second);
      else if (always && (b == "orange" || b == "white")) row(b, r, Cell{});
    }
  }
  row("all", "all", all);
  const std::string contrast_label = "all, contrast >= " + Num(min_contrast, "%g");
  if (has_contrast) {
    for (const std::string& b : order) {
      const auto it = contrast_cells.find(b);
      row(b, contrast_label, it != contrast_cells.end() ? it->second : Cell{});
    }
    row("all", contrast_label, contrast_all);
  }
  std::printf("\nFalse detections: %s of %d ball-free images. Not scored: %d images with the ball partly outside the "
              "frame.%s\n",
              Pct(false_det, ball_free).c_str(), ball_free, partial,
              missing_rows ? (" " + std::to_string(missing_rows) + " truth frames have no detections row (counted as "
                              "not detected).").c_str()
                           : "");
  if (has_contrast)
    std::printf("\nLow contrast: %s of the %d images with the ball fully visible have a contrast < %s grey levels "
                "(truth.csv's l_contrast / r_contrast: the ball hardly differs from the image without it, e.g. a white "
                "ball lit from behind over the dark table)%s.\n",
                Pct(low_contrast, all.images).c_str(), all.images, Num(min_contrast, "%g").c_str(),
                low_contrast ? ("; " + Pct(low_found, low_contrast) + " of those were found").c_str() : "");

  // --summary: one tab-separated line (see the header); kept_* < 0 = not applicable.
  auto write_summary = [&](long kept_video, long kept_truth) -> int {
    if (summary_path.empty()) return 0;
    std::string t = title;
    for (char& ch : t)
      if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
    std::string line = t + "\t" + std::to_string(all.images) + "\t" + std::to_string(all.found) + "\t" +
                       std::to_string(all.within_1px) + "\t" +
                       (all.err.empty() ? std::string() : Num(Quantile(all.err, 0.5), "%.4f")) + "\t" +
                       std::to_string(false_det) + "\t" + std::to_string(ball_free) + "\t" +
                       (kept_video < 0 ? std::string() : std::to_string(kept_video)) + "\t" +
                       (kept_truth < 0 ? std::string() : std::to_string(kept_truth)) + "\t";
    for (int n : {contrast_all.images, contrast_all.found, contrast_all.within_1px})
      line += (has_contrast ? std::to_string(n) : std::string()) + "\t";
    for (size_t k = 0; k < all.err.size(); ++k) {
      if (k) line += ",";
      line += Num(all.err[k], "%.3f");
    }
    line += "\n";
    std::FILE* out = std::fopen(summary_path.c_str(), "a");
    if (!out) {
      std::cerr << "footage_score: " << summary_path << ": cannot open for appending\n";
      return 1;
    }
    const bool ok = std::fputs(line.c_str(), out) >= 0;
    if (std::fclose(out) != 0 || !ok) {
      std::cerr << "footage_score: " << summary_path << ": write failed\n";
      return 1;
    }
    return 0;
  };

  if (truth_ds.empty()) return write_summary(-1, -1);
  auto a = ReadDatasetRows(truth_ds);
  if (!a) {
    std::cerr << "footage_score: " << a.error().message << "\n";
    return 1;
  }
  // "none": extract-dataset kept no throw from the video (it then writes no dataset).
  auto b = video_ds == "none" ? Result<std::vector<DatasetRow>>(std::vector<DatasetRow>{}) : ReadDatasetRows(video_ds);
  if (!b) {
    std::cerr << "footage_score: " << b.error().message << "\n";
    return 1;
  }
  // Each footage throw's time span (first to last frame with it), half a frame either side.
  std::map<int, std::pair<double, double>> span;
  for (const auto& [frame, t] : *truth) {
    if (t.throw_id == 0) continue;
    auto it = span.find(t.throw_id);
    if (it == span.end()) span[t.throw_id] = {t.t_ms, t.t_ms};
    else it->second = {std::min(it->second.first, t.t_ms), std::max(it->second.second, t.t_ms)};
  }
  auto assign = [&span](const std::vector<DatasetRow>& rows, int* unassigned) {
    std::map<int, DatasetRow> out;
    for (const DatasetRow& r : rows) {
      int id = 0;
      for (const auto& [k, s] : span)
        if (r.t11_ms >= s.first - 10 && r.t11_ms <= s.second + 10) id = k;
      if (id == 0 || out.count(id)) ++*unassigned;
      else out[id] = r;
    }
    return out;
  };
  int a_extra = 0, b_extra = 0;
  const auto ka = assign(*a, &a_extra), kb = assign(*b, &b_extra);
  int both = 0, spin_same = 0;
  std::vector<double> dx, dz, dt;
  for (const auto& [id, ra] : ka) {
    const auto it = kb.find(id);
    if (it == kb.end()) continue;
    ++both;
    spin_same += ra.spin == it->second.spin;
    dx.push_back(std::fabs(ra.x_hit - it->second.x_hit));
    dz.push_back(std::fabs(ra.z_hit - it->second.z_hit));
    dt.push_back(std::fabs(ra.t11_ms - it->second.t11_ms));
  }
  std::printf("\n| throws in footage | kept by truth | kept from video | kept by both | truth only | video only | "
              "extra video rows | spin class agrees | median abs dx_hit (cm) | median abs dz_hit (cm) | median abs dt11 (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::printf("| %zu | %zu | %zu | %d | %zu | %zu | %d | %s | %s | %s | %s |\n", span.size(), ka.size(), kb.size(), both,
              ka.size() - static_cast<size_t>(both), kb.size() - static_cast<size_t>(both), b_extra,
              both ? Pct(spin_same, both).c_str() : "-", Num(Quantile(dx, 0.5)).c_str(), Num(Quantile(dz, 0.5)).c_str(),
              Num(Quantile(dt, 0.5), "%.1f").c_str());
  if (a_extra) std::printf("\n(%d truth-dataset rows fall in no footage throw or repeat one.)\n", a_extra);
  std::fflush(stdout);
  return write_summary(static_cast<long>(kb.size()), static_cast<long>(ka.size()));
}

}  // namespace
}  // namespace spinstrike

int main(int argc, char** argv) { return spinstrike::Run(argc, argv); }
