#include <libfccp/csv.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

#include "spinstrike/io.hpp"

namespace spinstrike {

struct CsvReader::Impl {
  std::string data;  // FromString keeps its bytes alive here
  std::unique_ptr<::io::LineReader> lines;
};

CsvReader::~CsvReader() = default;
CsvReader::CsvReader(CsvReader&&) noexcept = default;
CsvReader& CsvReader::operator=(CsvReader&&) noexcept = default;

namespace {

// Splits a line on commas, trimming spaces. Quoted fields are not part of our formats; a
// quote is kept as text (and fails number parsing with a clear message).
void SplitFields(const char* line, std::vector<std::string>& out) {
  out.clear();
  const char* p = line;
  while (true) {
    const char* q = p;
    while (*q != '\0' && *q != ',') ++q;
    const char* b = p;
    const char* e = q;
    while (b < e && (*b == ' ' || *b == '\t')) ++b;
    while (e > b && (e[-1] == ' ' || e[-1] == '\t')) --e;
    out.emplace_back(b, e);
    if (*q == '\0') break;
    p = q + 1;
  }
}

bool IsBlank(const char* line) {
  for (; *line != '\0'; ++line)
    if (*line != ' ' && *line != '\t' && *line != ',') return false;
  return true;
}

}  // namespace

Result<CsvReader> CsvReader::Open(const std::string& path, const std::vector<std::string>& required) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{path + ": file not found"};
  if (std::filesystem::is_directory(path, ec)) return Error{path + ": is a folder, expected a CSV file"};
  CsvReader r;
  r.file_ = path;
  r.impl_ = std::make_unique<Impl>();
  try {
    r.impl_->lines = std::make_unique<::io::LineReader>(path);
  } catch (const std::exception& e) {
    return Error{path + ": cannot read: " + std::strerror(errno)};
  }
  if (Status s = r.ReadHeader(required); !s) return s.error();
  return r;
}

Result<CsvReader> CsvReader::FromString(const std::string& name, const std::string& text,
                                        const std::vector<std::string>& required) {
  CsvReader r;
  r.file_ = name;
  r.impl_ = std::make_unique<Impl>();
  r.impl_->data = text;
  const char* b = r.impl_->data.data();
  r.impl_->lines = std::make_unique<::io::LineReader>(name, b, b + r.impl_->data.size());
  if (Status s = r.ReadHeader(required); !s) return s.error();
  return r;
}

Status CsvReader::ReadHeader(const std::vector<std::string>& required) {
  char* line = nullptr;
  try {
    line = impl_->lines->next_line();
  } catch (const std::exception& e) {
    return Error{file_ + ":1: header line is too long or unreadable"};
  }
  if (line == nullptr) return Error{file_ + ": empty file, expected a header row"};
  if (std::strlen(line) >= 3 && static_cast<unsigned char>(line[0]) == 0xEF &&
      static_cast<unsigned char>(line[1]) == 0xBB && static_cast<unsigned char>(line[2]) == 0xBF)
    line += 3;  // UTF-8 byte-order mark
  SplitFields(line, header_);
  for (size_t i = 0; i < header_.size(); ++i) {
    if (header_[i].empty()) continue;
    if (!index_.emplace(header_[i], static_cast<int>(i)).second)
      return Error{file_ + ":1: column '" + header_[i] + "' appears twice in the header"};
  }
  std::string missing;
  for (const auto& col : required)
    if (!Has(col)) missing += (missing.empty() ? "" : ", ") + col;
  if (!missing.empty()) {
    std::string expected;
    for (const auto& col : required) expected += (expected.empty() ? "" : ",") + col;
    return Error{file_ + ":1: missing column(s) " + missing + " (expected header with " + expected + ")"};
  }
  return Status::Ok();
}

int CsvReader::Column(const std::string& column) const {
  auto it = index_.find(column);
  return it == index_.end() ? -1 : it->second;
}

unsigned CsvReader::line() const { return impl_->lines->get_file_line(); }

Result<bool> CsvReader::Next() {
  while (true) {
    char* raw = nullptr;
    try {
      raw = impl_->lines->next_line();
    } catch (const std::exception&) {
      return Error{file_ + ":" + std::to_string(line() + 1) + ": line is too long (broken line endings?)"};
    }
    if (raw == nullptr) return false;
    if (IsBlank(raw)) continue;
    SplitFields(raw, fields_);
    if (fields_.size() != header_.size())
      return Error{file_ + ":" + std::to_string(line()) + ": " + std::to_string(fields_.size()) +
                   " fields, the header has " + std::to_string(header_.size()) + " (truncated line?)"};
    return true;
  }
}

Result<double> CsvReader::Number(int column) const {
  const std::string& text = fields_[static_cast<size_t>(column)];
  if (text.empty()) return std::numeric_limits<double>::quiet_NaN();
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0') {
    return Error{file_ + ":" + std::to_string(line()) + ": column '" + header_[static_cast<size_t>(column)] +
                 "': expected a number, got '" + text + "'"};
  }
  if (errno == ERANGE && std::isfinite(v) && v != 0.0) { /* subnormal: accept */ }
  return v;
}

Result<double> CsvReader::FiniteNumber(int column) const {
  auto v = Number(column);
  if (!v) return v;
  if (!std::isfinite(*v))
    return Error{file_ + ":" + std::to_string(line()) + ": column '" + header_[static_cast<size_t>(column)] +
                 "': expected a finite number, got '" + fields_[static_cast<size_t>(column)] + "'"};
  return v;
}

Result<CsvWriter> CsvWriter::Open(const std::string& path, const std::vector<std::string>& header,
                                  int precision) {
  auto file = AtomicFile::Open(path);
  if (!file) return file.error();
  CsvWriter w;
  w.file_ = std::move(*file);
  w.columns_ = header.size();
  w.precision_ = precision;
  std::string line;
  for (size_t i = 0; i < header.size(); ++i) line += (i ? "," : "") + header[i];
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), w.file_.stream());
  return w;
}

void CsvWriter::Row(const std::vector<Field>& fields) {
  line_.clear();
  char buf[64];
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) line_ += ',';
    const Field& f = fields[i];
    if (f.is_text) {
      line_ += f.text;
    } else if (std::isnan(f.number)) {
      // empty field: "not measured"
    } else if (f.number == std::floor(f.number) && std::abs(f.number) < 1e15) {
      std::snprintf(buf, sizeof buf, "%.0f", f.number);
      line_ += buf;
    } else {
      std::snprintf(buf, sizeof buf, "%.*g", precision_, f.number);
      line_ += buf;
    }
  }
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), file_.stream());
}

Status CsvWriter::Commit() { return file_.Commit(); }

}  // namespace spinstrike
