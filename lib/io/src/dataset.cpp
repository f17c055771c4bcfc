#include <cmath>
#include <set>

#include "spinstrike/io.hpp"

namespace spinstrike {

namespace {
constexpr double kImplausible = 1e15;
}  // namespace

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
      // Beyond any unit's plausible range (an epoch time in ms is ~1.7e12): such values
      // overflow the fits' squares to inf, so they are rejected here, naming the field.
      if (std::fabs(*v) >= kImplausible)
        return Error{path + ":" + std::to_string(r.line()) + ": column '" + DatasetColumns()[3 + k] +
                     "': implausible value " + r.Text(col[3 + k]) + " (|value| must be < 1e15)"};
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

std::string DatasetPointsPath(const std::string& dataset_path) {
  const size_t slash = dataset_path.find_last_of('/');
  const size_t dot = dataset_path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return dataset_path + "_points.csv";
  return dataset_path.substr(0, dot) + "_points" + dataset_path.substr(dot);
}

Result<ThrowPoints> ReadThrowPoints(const std::string& path) {
  auto reader = CsvReader::Open(path, {"throw", "point", "t_ms", "x_cm", "y_cm", "z_cm"});
  if (!reader) return reader.error();
  CsvReader& r = *reader;
  const int c_throw = r.Column("throw"), c_point = r.Column("point"), c_t = r.Column("t_ms"), c_x = r.Column("x_cm"),
            c_y = r.Column("y_cm"), c_z = r.Column("z_cm");
  ThrowPoints out;
  while (true) {
    auto more = r.Next();
    if (!more) return more.error();
    if (!*more) break;
    double v[6];
    const int cols[6] = {c_throw, c_point, c_t, c_x, c_y, c_z};
    for (int k = 0; k < 6; ++k) {
      auto n = r.FiniteNumber(cols[k]);
      if (!n) return n.error();
      v[k] = *n;
    }
    auto& pts = out[static_cast<int>(v[0])];
    if (static_cast<int>(v[1]) != static_cast<int>(pts.size()) + 1)
      return Error{path + ":" + std::to_string(r.line()) + ": column 'point': expected point " +
                   std::to_string(pts.size() + 1) + " of throw " + std::to_string(static_cast<int>(v[0]))};
    if (!pts.empty() && v[2] <= pts.back().t_ms)
      return Error{path + ":" + std::to_string(r.line()) + ": column 't_ms': time does not increase within throw " +
                   std::to_string(static_cast<int>(v[0]))};
    pts.push_back({v[2], v[3], v[4], v[5]});
  }
  return out;
}

Status WriteThrowPoints(const std::string& path, const ThrowPoints& points) {
  auto w = CsvWriter::Open(path, {"throw", "point", "t_ms", "x_cm", "y_cm", "z_cm"}, 17);
  if (!w) return w.error();
  for (const auto& [id, pts] : points)
    for (size_t k = 0; k < pts.size(); ++k)
      w->Row({id, static_cast<int>(k + 1), pts[k].t_ms, pts[k].x_cm, pts[k].y_cm, pts[k].z_cm});
  return w->Commit();
}

}  // namespace spinstrike
