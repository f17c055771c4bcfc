#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spinstrike/io.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike::report {
namespace {

std::string Temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("spinstrike_report_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(Plot, WritesAPngOfTheRequestedSizeWithInk) {
  Plot p;
  p.title = "predicted vs actual";
  p.x_label = "actual z (cm)";
  p.y_label = "predicted z (cm)";
  p.identity_line = true;
  p.equal_axes = true;
  Series s{"top", {10, 20, 30, 40}, {11, 19, 31, 38}, Series::Style::kPoints, -1};
  p.series.push_back(s);
  p.series.push_back(Histogram("hist", {1, 2, 2, 3, 3, 3}, 3));
  const std::string path = Temp("plot.png");
  ASSERT_TRUE(WritePng(p, path).ok());
  const cv::Mat img = cv::imread(path);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 560);
  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(gray < 128), 500);  // axes, labels and points were drawn
}

TEST(Plot, NoFiniteDataIsAnErrorNamingThePath) {
  Plot p;
  p.title = "empty";
  p.series.push_back(Series{"x", {std::nan("")}, {1.0}, Series::Style::kLine, -1});
  const auto st = WritePng(p, Temp("empty.png"));
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("empty.png: plot 'empty' has no finite data"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(Temp("empty.png")));
}

TEST(Histogram, CountsEveryValueInsideTheRangeOnce) {
  const Series h = Histogram("h", {0.0, 0.5, 0.99, 1.0, 2.0, std::nan("")}, 2, 0.0, 2.0);
  double total = 0;
  for (size_t i = 1; i + 2 < h.y.size(); ++i) total += h.y[i];
  EXPECT_EQ(total, 5.0);
}

TEST(Markdown, TablesEscapePipesAndFixedShowsNanAsDash) {
  Markdown md;
  md.Heading(1, "Report");
  md.Table({"a", "b"}, {{"x|y", Fixed(1.23456, 2)}, {Fixed(std::nan(""), 1), "z"}});
  EXPECT_NE(md.text().find("| x\\|y | 1.23 |"), std::string::npos) << md.text();
  EXPECT_NE(md.text().find("| — | z |"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike::report
