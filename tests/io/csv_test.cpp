#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "spinstrike/io.hpp"

namespace spinstrike {
namespace {

std::string TempDir() {
  auto dir = std::filesystem::temp_directory_path() / ("spinstrike_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(CsvReader, FindsColumnsByNameAndReadsEmptyAndNanAsNotMeasured) {
  auto r = CsvReader::FromString("log.csv", "t_ms,extra,x\r\n1.5,foo,2\r\n2.5,bar,\n3.5,baz,NaN\n", {"x", "t_ms"});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const int t = r->Column("t_ms"), x = r->Column("x");
  ASSERT_TRUE(*r->Next());
  EXPECT_EQ(*r->Number(t), 1.5);
  EXPECT_EQ(*r->Number(x), 2.0);
  ASSERT_TRUE(*r->Next());
  EXPECT_TRUE(std::isnan(*r->Number(x)));
  ASSERT_TRUE(*r->Next());
  EXPECT_TRUE(std::isnan(*r->Number(x)));
  EXPECT_FALSE(*r->Next());
}

TEST(CsvReader, MissingColumnsAreNamedTogether) {
  auto r = CsvReader::FromString("log.csv", "frame,t_ms\n1,2\n", {"frame", "t_ms", "lu", "lv"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("log.csv:1: missing column(s) lu, lv"), std::string::npos) << r.error().message;
}

TEST(CsvReader, TextInANumberFieldNamesFileLineAndColumn) {
  auto r = CsvReader::FromString("log.csv", "a,b\n1,2\n3,oops\n", {"a", "b"});
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(*r->Next());
  ASSERT_TRUE(*r->Next());
  auto v = r->Number(r->Column("b"));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().message, "log.csv:3: column 'b': expected a number, got 'oops'");
}

TEST(CsvReader, TruncatedRowIsAnErrorWithItsLine) {
  auto r = CsvReader::FromString("log.csv", "a,b,c\n1,2,3\n4,5\n");
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(*r->Next());
  auto next = r->Next();
  ASSERT_FALSE(next.ok());
  EXPECT_NE(next.error().message.find("log.csv:3: 2 fields, the header has 3"), std::string::npos);
}

TEST(CsvReader, EmptyAndMissingFilesAreClearErrors) {
  EXPECT_EQ(CsvReader::FromString("e.csv", "").error().message, "e.csv: empty file, expected a header row");
  EXPECT_EQ(CsvReader::Open("/nonexistent/x.csv").error().message, "/nonexistent/x.csv: file not found");
}

TEST(CsvReader, FiniteNumberRejectsInfinity) {
  auto r = CsvReader::FromString("a.csv", "v\ninf\n");
  ASSERT_TRUE(*r->Next());
  EXPECT_FALSE(r->FiniteNumber(0).ok());
}

TEST(CsvWriter, RoundTripsNumbersAndWritesNanAsEmpty) {
  const std::string path = TempDir() + "/w.csv";
  {
    auto w = CsvWriter::Open(path, {"a", "b", "c"});
    ASSERT_TRUE(w.ok());
    w->Row({1, 0.1234567890123, std::nan("")});
    w->Row({"text", -2.5, 3});
    ASSERT_TRUE(w->Commit().ok());
  }
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(all, "a,b,c\n1,0.123456789,\ntext,-2.5,3\n");
}

TEST(AtomicFile, UncommittedOutputNeverReplacesTheExistingFile) {
  const std::string path = TempDir() + "/keep.txt";
  ASSERT_TRUE(WriteFileAtomically(path, "old").ok());
  {
    auto f = AtomicFile::Open(path);
    ASSERT_TRUE(f.ok());
    std::fputs("half-written", f->stream());
    // destroyed without Commit(), as when a command fails midway
  }
  EXPECT_EQ(*ReadFile(path), "old");
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(AtomicFile, MissingFolderIsNamed) {
  auto f = AtomicFile::Open("/nonexistent-dir/out.csv");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("folder /nonexistent-dir does not exist"), std::string::npos);
}

}  // namespace
}  // namespace spinstrike
