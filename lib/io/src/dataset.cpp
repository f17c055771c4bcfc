#include <cmath>
#include <set>

#include "spinstrike/io.hpp"

namespace spinstrike {

const std::vector<std::string>& DatasetColumns() {
  static const std::vector<std::string> cols = {"throw", "spin",  "n_points", "t11_ms", "x2",    "y2",
                                                "z2",    "x11",   "y11",      "z11",    "vx11",  "vy11",
                                                "vz11",  "az11",  "az_vy11",  "x_hit",  "z_hit", "t_hit_ms"};
  return cols;
}

double Dataset::Extra(const DatasetRow& row, const std::string& column) const {
  for (size_t i = 0; i < extra_columns.size() && i < row.extra.size(); ++i)
    if (extra_columns[i] == column) return row.extra[i];
  return std::nan("");
}

Result<Dataset> ReadDataset(const std::string& path) {
  auto reader = CsvReader::Open(path, DatasetColumns());
  if (!reader) return reader.error();
  CsvReader& r = *reader;
  Dataset ds;
  ds.path = path;
  std::set<std::string> required(DatasetColumns().begin(), DatasetColumns().end());
  std::vector<int> extra_index;
  for (size_t i = 0; i < r.header().size(); ++i) {
    const std::string& name = r.header()[i];
    if (name.empty() || required.count(name) != 0) continue;
    ds.extra_columns.push_back(name);
    extra_index.push_back(static_cast<int>(i));
  }
  std::vector<int> col;
  for (const auto& c : DatasetColumns()) col.push_back(r.Column(c));
  std::set<int> seen;
  while (true) {
    auto more = r.Next();
    if (!more) return more.error();
    if (!*more) break;
    DatasetRow row;
    double* numeric[] = {&row.t11_ms, &row.x2,  &row.y2,    &row.z2,      &row.x11,   &row.y11,
                         &row.z11,    &row.vx11, &row.vy11, &row.vz11,    &row.az11,  &row.az_vy11,
                         &row.x_hit,  &row.z_hit, &row.t_hit_ms};
    auto id = r.FiniteNumber(col[0]);
    if (!id) return id.error();
    if (*id != std::floor(*id) || *id < 0 || *id > 2e9)
      return Error{path + ":" + std::to_string(r.line()) + ": column 'throw': expected a non-negative integer"};
    row.throw_id = static_cast<int>(*id);
    if (!seen.insert(row.throw_id).second)
      return Error{path + ":" + std::to_string(r.line()) + ": column 'throw': duplicate throw " +
                   std::to_string(row.throw_id)};
    row.spin = r.Text(col[1]);
    if (row.spin != "top" && row.spin != "back" && row.spin != "none")
      return Error{path + ":" + std::to_string(r.line()) + ": column 'spin': expected top, back or none, got '" +
                   row.spin + "'"};
    auto n = r.FiniteNumber(col[2]);
    if (!n) return n.error();
    row.n_points = static_cast<int>(*n);
    for (size_t k = 0; k < 15; ++k) {
      auto v = r.FiniteNumber(col[3 + k]);
      if (!v) return v.error();
      *numeric[k] = *v;
    }
    for (int idx : extra_index) {
      auto v = r.Number(idx);
      row.extra.push_back(v.ok() ? *v : std::nan(""));
    }
    ds.rows.push_back(std::move(row));
  }
  if (ds.rows.empty()) return Error{path + ": no throws (only a header)"};
  return ds;
}

Status WriteDataset(const std::string& path, const Dataset& ds) {
  std::vector<std::string> header = DatasetColumns();
  header.insert(header.end(), ds.extra_columns.begin(), ds.extra_columns.end());
  auto w = CsvWriter::Open(path, header, 10);
  if (!w) return w.error();
  for (const auto& row : ds.rows) {
    std::vector<CsvWriter::Field> f = {row.throw_id, row.spin,  row.n_points, row.t11_ms, row.x2,    row.y2,
                                       row.z2,       row.x11,   row.y11,      row.z11,    row.vx11,  row.vy11,
                                       row.vz11,     row.az11,  row.az_vy11,  row.x_hit,  row.z_hit, row.t_hit_ms};
    for (size_t i = 0; i < ds.extra_columns.size(); ++i) f.emplace_back(i < row.extra.size() ? row.extra[i] : std::nan(""));
    w->Row(f);
  }
  return w->Commit();
}

}  // namespace spinstrike
