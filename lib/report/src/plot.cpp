#include <plplot.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "spinstrike/report.hpp"

namespace spinstrike::report {
namespace {

// Colour-blind-safe palette (Okabe-Ito), index 0 is black.
constexpr int kPalette[8][3] = {{0, 0, 0},     {0, 114, 178},  {213, 94, 0},  {0, 158, 115},
                                {204, 121, 167}, {230, 159, 0}, {86, 180, 233}, {120, 120, 120}};

void Range(const Plot& p, bool x_axis, double* lo, double* hi) {
  *lo = x_axis ? p.x_min : p.y_min;
  *hi = x_axis ? p.x_max : p.y_max;
  double dlo = 1e300, dhi = -1e300;
  for (const auto& s : p.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double v = x_axis ? s.x[i] : s.y[i];
      dlo = std::min(dlo, v);
      dhi = std::max(dhi, v);
    }
  if (std::isnan(*lo)) *lo = dlo;
  if (std::isnan(*hi)) *hi = dhi;
  if (*hi <= *lo) {
    const double pad = std::max(1e-9, std::abs(*lo) * 0.05 + 0.5);
    *lo -= pad;
    *hi += pad;
  } else if (std::isnan(x_axis ? p.x_min : p.y_min) || std::isnan(x_axis ? p.x_max : p.y_max)) {
    const double pad = 0.04 * (*hi - *lo);
    if (std::isnan(x_axis ? p.x_min : p.y_min)) *lo -= pad;
    if (std::isnan(x_axis ? p.x_max : p.y_max)) *hi += pad;
  }
}

// Draws the finite runs of a series.
void DrawSeries(const Series& s) {
  std::vector<PLFLT> xs, ys;
  auto flush = [&] {
    if (xs.empty()) return;
    const PLINT n = static_cast<PLINT>(xs.size());
    if (s.style == Series::Style::kLine || s.style == Series::Style::kLinePoints || s.style == Series::Style::kSteps)
      plline(n, xs.data(), ys.data());
    if (s.style == Series::Style::kPoints || s.style == Series::Style::kLinePoints) plpoin(n, xs.data(), ys.data(), 17);
    xs.clear();
    ys.clear();
  };
  for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      flush();
      continue;
    }
    if (s.style == Series::Style::kSteps && !xs.empty()) {
      xs.push_back(s.x[i]);
      ys.push_back(ys.back());
    }
    xs.push_back(s.x[i]);
    ys.push_back(s.y[i]);
  }
  flush();
}

}  // namespace

Status WritePng(const Plot& p, const std::string& path) {
  bool any = false;
  for (const auto& s : p.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) any = any || (std::isfinite(s.x[i]) && std::isfinite(s.y[i]));
  if (!any) return Error{path + ": plot '" + p.title + "' has no finite data"};
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    return Error{path + ": cannot write: folder " + parent.string() + " does not exist"};

  double x0, x1, y0, y1;
  Range(p, true, &x0, &x1);
  Range(p, false, &y0, &y1);
  if (p.equal_axes) {
    x0 = y0 = std::min(x0, y0);
    x1 = y1 = std::max(x1, y1);
  }
  std::random_device rd;
  const std::string tmp = path + ".tmp-" + std::to_string(rd()) + ".png";

  PLINT stream = 0;
  plmkstrm(&stream);
  plsdev("pngcairo");
  plsfnam(tmp.c_str());
  plspage(0, 0, p.width_px, p.height_px, 0, 0);
  plscolbg(255, 255, 255);
  for (int i = 0; i < 8; ++i) plscol0(i + 1, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
  plscol0(15, 200, 200, 200);
  plinit();
  plcol0(1);
  plschr(0, 0.9);
  plenv(x0, x1, y0, y1, p.equal_axes ? 1 : 0, -2);  // viewport and window only
  plcol0(15);
  plbox("g", 0, 0, "g", 0, 0);  // light grid
  plcol0(1);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  plssym(0, 1.6);
  pllab(p.x_label.c_str(), p.y_label.c_str(), p.title.c_str());
  if (p.identity_line) {
    plcol0(8);
    PLFLT lx[2] = {std::max(x0, y0), std::min(x1, y1)};
    plline(2, lx, lx);
  }
  std::vector<int> colours;
  int next = 2;
  for (const auto& s : p.series) {
    const int col = s.color >= 0 ? (s.color % 8) + 1 : next++;
    if (next > 8) next = 2;
    colours.push_back(col);
    plcol0(col);
    plwidth(1.5);
    DrawSeries(s);
  }
  // Legend for labelled series.
  std::vector<std::string> texts;
  std::vector<PLINT> opts, text_colors, line_colors, line_styles, symbol_colors, symbol_numbers;
  std::vector<PLFLT> line_widths, symbol_scales;
  for (size_t i = 0; i < p.series.size(); ++i) {
    const Series& s = p.series[i];
    if (s.label.empty()) continue;
    texts.push_back(s.label);
    const bool points = s.style == Series::Style::kPoints;
    opts.push_back(points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE);
    text_colors.push_back(1);
    line_colors.push_back(colours[i]);
    line_styles.push_back(1);
    line_widths.push_back(1.5);
    symbol_colors.push_back(colours[i]);
    symbol_scales.push_back(1.0);
    symbol_numbers.push_back(1);
  }
  if (!texts.empty()) {
    std::vector<const char*> text_ptrs, symbols(texts.size(), "#(229)");
    for (const auto& t : texts) text_ptrs.push_back(t.c_str());
    PLFLT lw, lh;
    plcol0(1);
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE,
             0.02, 0.02, 0.08, 0, 1, 1, 0, 0, static_cast<PLINT>(texts.size()), opts.data(), 1.0, 0.8, 2.0, 1.0,
             text_colors.data(), text_ptrs.data(), nullptr, nullptr, nullptr, nullptr, line_colors.data(),
             line_styles.data(), line_widths.data(), symbol_colors.data(), symbol_scales.data(),
             symbol_numbers.data(), symbols.data());
  }
  plend1();
  if (!std::filesystem::exists(tmp, ec)) return Error{path + ": PLplot wrote no image (pngcairo driver missing?)"};
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return Error{path + ": cannot write: " + ec.message()};
  }
  return Status::Ok();
}

Series Histogram(const std::string& label, const std::vector<double>& values, int bins, double lo, double hi) {
  Series s;
  s.label = label;
  s.style = Series::Style::kSteps;
  double dlo = 1e300, dhi = -1e300;
  for (double v : values)
    if (std::isfinite(v)) {
      dlo = std::min(dlo, v);
      dhi = std::max(dhi, v);
    }
  if (std::isnan(lo)) lo = dlo;
  if (std::isnan(hi)) hi = dhi;
  if (bins < 1 || !(hi > lo)) {
    if (dlo > dhi) return s;
    lo = dlo - 0.5;
    hi = dhi + 0.5;
    bins = std::max(bins, 1);
  }
  std::vector<double> counts(static_cast<size_t>(bins), 0.0);
  const double width = (hi - lo) / bins;
  for (double v : values) {
    if (!std::isfinite(v) || v < lo || v > hi) continue;
    const int b = std::min(bins - 1, static_cast<int>((v - lo) / width));
    counts[static_cast<size_t>(b)] += 1.0;
  }
  s.x.push_back(lo);
  s.y.push_back(0.0);
  for (int b = 0; b < bins; ++b) {
    s.x.push_back(lo + b * width);
    s.y.push_back(counts[static_cast<size_t>(b)]);
  }
  s.x.push_back(hi);
  s.y.push_back(counts.back());
  s.x.push_back(hi);
  s.y.push_back(0.0);
  return s;
}

}  // namespace spinstrike::report
