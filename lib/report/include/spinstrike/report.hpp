// spinstrike/report.hpp — what every `--report DIR` is made of: a Markdown document with
// tables and images, and PNG plots drawn with PLplot (lines, points, histograms,
// predicted-vs-actual). Offline only; not thread-safe (PLplot keeps global state).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike::report {

inline constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();

struct Series {
  enum class Style { kLine, kPoints, kLinePoints, kSteps };
  std::string label;  // legend text; empty: not in the legend
  std::vector<double> x, y;  // NaN pairs are skipped (and break a line)
  Style style = Style::kLine;
  int color = -1;  // palette index 0..7; -1 picks the next one
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  double x_min = kAuto, x_max = kAuto, y_min = kAuto, y_max = kAuto;
  bool identity_line = false;  // draw y = x (predicted vs actual)
  bool equal_axes = false;     // same range on both axes
  int width_px = 800, height_px = 560;
};

// Draws the plot into a PNG (pngcairo) written atomically. Error names the path when the
// plot has no finite data or cannot be written.
Status WritePng(const Plot& plot, const std::string& path);

// A histogram as a step series (bins of equal width over [lo, hi]; NaN bounds: data range).
Series Histogram(const std::string& label, const std::vector<double>& values, int bins, double lo = kAuto,
                 double hi = kAuto);

// Number formatting for tables: fixed decimals, "—" for NaN.
std::string Fixed(double value, int decimals);
// An error-statistics cell "mae ± sd (n)", "—" when n is 0.
std::string MaeSd(double mae, double sd, int n, int decimals);

// A Markdown document built in order.
class Markdown {
 public:
  void Heading(int level, const std::string& text);
  void Paragraph(const std::string& text);
  void Bullets(const std::vector<std::string>& items);
  void Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  // An image by its path relative to the report file.
  void Image(const std::string& relative_path, const std::string& alt);
  void Code(const std::string& text);
  const std::string& text() const { return text_; }
  Status Write(const std::string& path) const;  // atomic

 private:
  std::string text_;
};

}  // namespace spinstrike::report
