#include <gtest/gtest.h>

#include <filesystem>

#include "spinstrike/io.hpp"

namespace spinstrike {
namespace {

std::string Temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("spinstrike_dataset_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

const char* kHeader = "throw,spin,n_points,t11_ms,x2,y2,z2,x11,y11,z11,vx11,vy11,vz11,az11,az_vy11,x_hit,z_hit,t_hit_ms";

TEST(Dataset, RoundTripsRequiredAndExtraColumns) {
  Dataset ds;
  ds.extra_columns = {"bounce_y", "residual"};
  DatasetRow r;
  r.throw_id = 3;
  r.spin = "back";
  r.n_points = 40;
  r.vy11 = -612.5;
  r.az_vy11 = -0.4125;
  r.extra = {55.5, std::nan("")};
  ds.rows.push_back(r);
  const std::string p = Temp("d.csv");
  ASSERT_TRUE(WriteDataset(p, ds).ok());
  auto back = ReadDataset(p);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->rows.size(), 1u);
  EXPECT_EQ(back->rows[0].spin, "back");
  EXPECT_EQ(back->rows[0].vy11, -612.5);
  EXPECT_EQ(back->Extra(back->rows[0], "bounce_y"), 55.5);
  EXPECT_TRUE(std::isnan(back->Extra(back->rows[0], "residual")));
}

TEST(Dataset, BadRowsAreNamedByFileLineAndColumn) {
  const std::string p = Temp("bad.csv");
  ASSERT_TRUE(WriteFileAtomically(p, std::string(kHeader) + "\n1,top,30,1,1,1,1,1,1,1,1,1,1,1,nan,1,1,1\n").ok());
  EXPECT_EQ(ReadDataset(p).error().message, p + ":2: column 'az_vy11': expected a finite number, got 'nan'");
  ASSERT_TRUE(WriteFileAtomically(p, std::string(kHeader) + "\n1,sidespin,30,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1\n").ok());
  EXPECT_EQ(ReadDataset(p).error().message, p + ":2: column 'spin': expected top, back or none, got 'sidespin'");
  ASSERT_TRUE(WriteFileAtomically(p, std::string(kHeader) + "\n").ok());
  EXPECT_EQ(ReadDataset(p).error().message, p + ": no throws (only a header)");
  ASSERT_TRUE(WriteFileAtomically(p, "throw,spin\n1,top\n").ok());
  EXPECT_NE(ReadDataset(p).error().message.find("missing column(s) n_points"), std::string::npos);
}

TEST(ThrowPoints, RoundTripAndOutOfOrderTimesAreRejected) {
  EXPECT_EQ(DatasetPointsPath("out/dataset.csv"), "out/dataset_points.csv");
  EXPECT_EQ(DatasetPointsPath("a.b/data"), "a.b/data_points.csv");
  ThrowPoints pts;
  pts[2] = {{0.0, 1, 2, 3}, {16.7, 1.5, -8, 3.2}};
  const std::string p = Temp("p.csv");
  ASSERT_TRUE(WriteThrowPoints(p, pts).ok());
  auto back = ReadThrowPoints(p);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ((*back)[2][1].y_cm, -8);
  ASSERT_TRUE(WriteFileAtomically(p, "throw,point,t_ms,x_cm,y_cm,z_cm\n1,1,5,0,0,0\n1,2,5,0,0,0\n").ok());
  EXPECT_EQ(ReadThrowPoints(p).error().message, p + ":3: column 't_ms': time does not increase within throw 1");
}

}  // namespace
}  // namespace spinstrike
