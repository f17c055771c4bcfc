// spinstrike/io.hpp — files people and robots exchange with spinstrike: CSV logs and
// tables, OpenCV FileStorage parameter files with format/version headers, and atomic
// writes (a crash never leaves a half-written output). Offline code (links OpenCV core).
// Every failure is an Error whose message names the file and the line, column or key.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "spinstrike/base.hpp"

namespace spinstrike {

// ---------------------------------------------------------------------------------------
// Files

// Writes to `<path>.tmp-XXXX` in the same folder and renames onto `path` on Commit(), so
// an existing file is replaced only by a complete one. Without Commit() the temporary file
// is removed in the destructor.
class AtomicFile {
 public:
  AtomicFile() = default;
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&& other) noexcept;

  static Result<AtomicFile> Open(const std::string& path);
  std::FILE* stream() { return file_; }
  Status Commit();  // flush, fsync, close and rename
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_path_;
  std::FILE* file_ = nullptr;
};

// Writes the whole text atomically.
Status WriteFileAtomically(const std::string& path, const std::string& text);
// Creates the folder and its parents; an Error names the path when it cannot.
Status EnsureDirectory(const std::string& dir);
// Reads a whole file; an Error names it when it is missing or unreadable.
Result<std::string> ReadFile(const std::string& path);
std::string JoinPath(const std::string& dir, const std::string& name);

// ---------------------------------------------------------------------------------------
// CSV

// Streams a CSV file with a header row. Columns are looked up by name; extra columns are
// ignored; an empty field or "nan" (any case) reads as NaN, "inf"/"-inf" as infinities.
// Only memory for one line is held, so logs of any length stream through.
class CsvReader {
 public:
  ~CsvReader();
  CsvReader(CsvReader&&) noexcept;
  CsvReader& operator=(CsvReader&&) noexcept;

  // Opens `path` and reads the header; an Error when missing, empty, or without any of
  // `required` columns (all missing ones are listed).
  static Result<CsvReader> Open(const std::string& path, const std::vector<std::string>& required = {});
  // Same, reading from memory (tests, fuzzing); `name` is used in messages.
  static Result<CsvReader> FromString(const std::string& name, const std::string& text,
                                      const std::vector<std::string>& required = {});

  const std::vector<std::string>& header() const { return header_; }
  bool Has(const std::string& column) const { return index_.count(column) != 0; }
  // Index of a column, or -1.
  int Column(const std::string& column) const;

  // Reads the next non-empty row into fields; false at the end of the file. A row with a
  // different number of fields than the header is an Error (file:line).
  Result<bool> Next();
  // Number of the current line in the file (1-based, header is line 1).
  unsigned line() const;
  const std::string& file() const { return file_; }

  // Field of the current row. Number(): an Error names file, line and column when the text
  // is not a number. Text(): the raw field.
  Result<double> Number(int column) const;
  const std::string& Text(int column) const { return fields_[static_cast<size_t>(column)]; }
  // Number() that also rejects NaN/inf with an error naming the column.
  Result<double> FiniteNumber(int column) const;

 private:
  CsvReader() = default;
  Status ReadHeader(const std::vector<std::string>& required);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string file_;
  std::vector<std::string> header_;
  std::map<std::string, int> index_;
  std::vector<std::string> fields_;
};

// Writes a CSV atomically: header on construction, rows as they come, rename on Commit().
// Numbers are written with %.*g (precision digits); NaN as an empty field.
class CsvWriter {
 public:
  static Result<CsvWriter> Open(const std::string& path, const std::vector<std::string>& header,
                                int precision = 10);
  // One row: each field is a number or text, as many as the header has.
  struct Field {
    Field(double v) : number(v), is_text(false) {}                 // NOLINT
    Field(int v) : number(v), is_text(false) {}                    // NOLINT
    Field(long v) : number(static_cast<double>(v)), is_text(false) {}  // NOLINT
    Field(long long v) : number(static_cast<double>(v)), is_text(false) {}  // NOLINT
    Field(bool) = delete;  // say 0/1 explicitly
    Field(const char* t) : text(t), is_text(true) {}               // NOLINT
    Field(std::string t) : text(std::move(t)), is_text(true) {}    // NOLINT
    double number = 0.0;
    std::string text;
    bool is_text;
  };
  void Row(const std::vector<Field>& fields);
  Status Commit();
  size_t columns() const { return columns_; }

 private:
  AtomicFile file_;
  size_t columns_ = 0;
  int precision_ = 10;
  std::string line_;
};

// ---------------------------------------------------------------------------------------
// Parameter files (OpenCV FileStorage YAML, `%YAML:1.0`, with `format` and `version`)

// A loaded FileStorage with the file name, for messages naming file and key.
struct ParamFile {
  std::string path;
  cv::FileStorage fs;
  int version = 0;
};

// Opens a parameter/config file and checks `format` equals `expected_format` and
// `version` is one of `versions`. Errors: missing/unreadable file, YAML syntax (OpenCV's
// message), missing or unknown format or version.
Result<ParamFile> OpenParamFile(const std::string& path, const std::string& expected_format,
                                const std::vector<int>& versions);

// Collects every problem found while reading a FileStorage node tree, so a loader can
// report all of them at once. Keys are written as paths ("launcher.top.speed_cm_s").
class NodeReader {
 public:
  explicit NodeReader(std::string file) : file_(std::move(file)) {}
  // Reads a finite number; records an error when missing (and required) or not finite.
  double Number(const cv::FileNode& parent, const std::string& key, const std::string& path,
                double fallback, bool required = false);
  int Integer(const cv::FileNode& parent, const std::string& key, const std::string& path, int fallback,
              bool required = false);
  std::string Text(const cv::FileNode& parent, const std::string& key, const std::string& path,
                   const std::string& fallback, bool required = false);
  // A sequence of finite numbers.
  std::vector<double> Numbers(const cv::FileNode& parent, const std::string& key, const std::string& path,
                              const std::vector<double>& fallback, bool required = false);
  // A matrix of the given size (OpenCV !!opencv-matrix or a flat sequence), as double.
  cv::Mat Matrix(const cv::FileNode& parent, const std::string& key, const std::string& path, int rows,
                 int cols, bool required = true);
  // Records an error for each key of a map not in `known` (catches typos in configs).
  void RejectUnknownKeys(const cv::FileNode& map, const std::string& path, const std::vector<std::string>& known);
  void Fail(const std::string& path, const std::string& what);
  bool ok() const { return problems_.empty(); }
  // All problems as one Error: "file: key: what; key: what".
  Error ToError() const;
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::string file_;
  std::vector<std::string> problems_;
};

// Serialises with cv::FileStorage in memory and writes atomically. `fill` writes the keys
// after `format` and `version`.
Status WriteParamFile(const std::string& path, const std::string& format, int version,
                      const std::function<void(cv::FileStorage&)>& fill);

// Provenance written into every parameter file (mrcal style): command line, inputs and
// their hashes, the project version and the time.
struct Provenance {
  std::string command;
  std::vector<std::pair<std::string, std::string>> inputs;  // (path, fnv1a-64 hex)
  std::string created_utc;
  std::string project_version;
};
Provenance MakeProvenance(const std::string& command, const std::vector<std::string>& input_paths);
void WriteProvenance(cv::FileStorage& fs, const Provenance& provenance);
// FNV-1a 64-bit of a file's bytes as 16 hex digits; "missing" when unreadable.
std::string HashFile(const std::string& path);

// ---------------------------------------------------------------------------------------
// Dataset CSV (INTERFACES.md): one row per throw, written by extract-dataset and read by
// fit-regressors, tune-fuzzy and evaluate-dataset. Points are counted from the throw's
// first valid stereo measurement (1-based); *_11 values are at point 11; t_hit_ms counts
// from point 11. Units cm, cm/s, cm/s^2, ms.

struct DatasetRow {
  int throw_id = 0;
  std::string spin;  // "top", "back" or "none"
  int n_points = 0;
  double t11_ms = 0;
  double x2 = 0, y2 = 0, z2 = 0;
  double x11 = 0, y11 = 0, z11 = 0;
  double vx11 = 0, vy11 = 0, vz11 = 0;
  double az11 = 0, az_vy11 = 0;
  double x_hit = 0, z_hit = 0, t_hit_ms = 0;
  std::vector<double> extra;  // values of Dataset::extra_columns, NaN where empty
};

struct Dataset {
  std::string path;
  std::vector<std::string> extra_columns;  // columns after the required ones, in file order
  std::vector<DatasetRow> rows;
  // Value of an extra column for a row, NaN if the column is absent.
  double Extra(const DatasetRow& row, const std::string& column) const;
};

// The required columns, in order.
const std::vector<std::string>& DatasetColumns();

// Reads a dataset. Errors (file:line: column ...): missing file, missing required columns,
// text in a number field, a non-finite required value, a spin other than top/back/none,
// duplicate throw ids, no rows at all. Extra columns are kept (numbers or empty).
Result<Dataset> ReadDataset(const std::string& path);
// Writes atomically: the required columns then `extra_columns`.
Status WriteDataset(const std::string& path, const Dataset& dataset);

// Companion of a dataset: the measured (triangulated, outlier-free) points of every throw,
// `throw,point,t_ms,x_cm,y_cm,z_cm`, point numbered from 1 like the dataset's. Physics-based
// and refined predictors need the points themselves, not only the point-11 features.
// Its path is the dataset's with "_points" before the extension (DatasetPointsPath).
using ThrowPoints = std::map<int, std::vector<WorldPoint>>;  // throw id -> points in time order
std::string DatasetPointsPath(const std::string& dataset_path);
// Errors: missing file or column, non-finite values, points of a throw out of order.
Result<ThrowPoints> ReadThrowPoints(const std::string& path);
// Numbers with 17 significant digits: the points read back are the points written.
Status WriteThrowPoints(const std::string& path, const ThrowPoints& points);

}  // namespace spinstrike
