// The bad-input tables, one per command. Each row: a name, the command line, the files it
// makes from the valid fixture, and what the one-line error must name. Placeholders: {F}
// fixture folder, {C} the case folder, {S} source tree, {OUT} the output, {M} the first
// line of the fixture's positions.csv with a measured ball (frames before it have none).
#include "bad_input.hpp"

namespace spinstrike::reliability {
namespace {

using Make = std::function<std::string()>;

std::string Fx(const std::string& name) { return Slurp(GetFixture().dir + "/" + name); }
std::string Src(const std::string& name) { return Slurp(GetFixture().source + "/" + name); }
int Measured() { return FirstMeasuredLine(Fx("sim/positions.csv"), "x_cm"); }

// ---- files of every kind, broken in the ways they break

// A CSV made from a fixture CSV.
Make Csv(const std::string& fixture_csv, std::function<std::string(const std::string&)> f) {
  return [fixture_csv, f] { return f(Fx(fixture_csv)); };
}
Make Text(const std::string& text) {
  return [text] { return text; };
}
Make Binary() {
  return [] {
    std::string b;
    for (int i = 0; i < 512; ++i) b += static_cast<char>((i * 37 + 11) & 0xFF);
    return b;
  };
}
std::string TruncateYaml(const std::string& text) {
  // Inside a flow sequence or a quoted string after the middle, else anywhere.
  for (size_t from : {text.size() / 2, size_t{0}})
    for (char c : {'[', '"'})
      if (const size_t at = text.find(c, from); at != std::string::npos) return text.substr(0, at + 2);
  return text.substr(0, text.size() / 2);
}
Make Yml(const std::string& path_in_source_or_fixture, std::function<std::string(const std::string&)> f,
         bool from_fixture = false) {
  return [=] { return f(from_fixture ? Fx(path_in_source_or_fixture) : Src(path_in_source_or_fixture)); };
}

// The same broken CSV rows for every CSV a command reads (positions-like logs with a time
// column). `arg` is the command line with {IN} where the broken file goes.
void CsvLogRows(std::vector<Case>& rows, const std::string& prefix, const std::string& fixture_csv,
                const std::string& arg, const std::string& time_col, const std::string& value_col,
                const std::string& missing_col, bool time_checked = true) {
  auto row = [&](const std::string& name, Make make, std::vector<std::string> expect, int code = 1) {
    std::string a = arg;
    a.replace(a.find("{IN}"), 4, "{C}/" + name + ".csv");
    rows.push_back({prefix + name, a, {{name + ".csv", make}}, expect, code});
  };
  const std::string in = "{C}/";
  row("empty", Text(""), {in + "empty.csv", "empty file"});
  row("header_only", Csv(fixture_csv, HeaderOnly), {in + "header_only.csv"});
  row("missing_column", Csv(fixture_csv, [=](const std::string& s) { return DropColumn(s, missing_col); }),
      {in + "missing_column.csv:1", missing_col});
  row("renamed_column",
      Csv(fixture_csv, [=](const std::string& s) { return RenameColumn(s, missing_col, missing_col + "_renamed"); }),
      {in + "renamed_column.csv:1", missing_col});
  row("text_in_number", Csv(fixture_csv, [=](const std::string& s) { return SetField(s, 3, time_col, "12x"); }),
      {in + "text_in_number.csv:3", time_col});
  row("nan_time", Csv(fixture_csv, [=](const std::string& s) { return SetField(s, 3, time_col, "nan"); }),
      {in + "nan_time.csv:3", time_col});
  row("inf_time", Csv(fixture_csv, [=](const std::string& s) { return SetField(s, 3, time_col, "inf"); }),
      {in + "inf_time.csv:3", time_col});
  // An infinite coordinate (a triangulation at zero disparity) is a frame without a ball,
  // like NaN or empty: accepted, the frame is skipped.
  row("inf_value_accepted", Csv(fixture_csv, [=](const std::string& s) { return SetField(s, 3, value_col, "-inf"); }),
      {}, 0);
  row("huge_time", Csv(fixture_csv, [=](const std::string& s) { return SetField(s, 3, time_col, "1e308"); }),
      {in + "huge_time.csv:4", time_col});
  if (time_checked) {
    row("unsorted_time", Csv(fixture_csv, [](const std::string& s) { return SwapLines(s, 3, 4); }),
        {in + "unsorted_time.csv:4", time_col});
    row("duplicate_time", Csv(fixture_csv, [](const std::string& s) { return DuplicateLine(s, 3); }),
        {in + "duplicate_time.csv:4", "duplicate"});
  }
  row("truncated", Csv(fixture_csv, [](const std::string& s) { return Truncate(s); }), {in + "truncated.csv:"});
  row("binary", Binary(), {in + "binary.csv"});
  // CRLF line endings (Windows tools, some loggers): accepted, read like LF.
  row("crlf_accepted", Csv(fixture_csv, Crlf), {}, 0);
}

// Rows for a FileStorage parameter file: another format, another version, empty, not YAML,
// truncated, unknown key, a number key set to text and to NaN. `base` reads the valid file.
void ParamRows(std::vector<Case>& rows, const std::string& prefix, Make base, const std::string& arg,
               const std::string& number_key, const std::string& number_path, const std::string& file_name,
               bool unknown_keys_rejected = true) {
  auto row = [&](const std::string& name, Make make, std::vector<std::string> expect, int code = 1) {
    std::string a = arg;
    const std::string dir = "{C}/" + name;
    for (size_t at = a.find("{IN}"); at != std::string::npos; at = a.find("{IN}")) a.replace(at, 4, dir + "/" + file_name);
    for (size_t at = a.find("{INDIR}"); at != std::string::npos; at = a.find("{INDIR}")) a.replace(at, 7, dir);
    rows.push_back({prefix + name, a, {{name + "/" + file_name, make}}, expect, code});
  };
  const auto path = [&](const std::string& name) { return "{C}/" + name + "/" + file_name; };
  row("empty", Text(""), {path("empty")});
  row("other_format", [base] { return Replace(base(), "format: spinstrike-", "format: spinstrike-other-"); },
      {path("other_format"), "format"});
  row("other_version", [base] { return SetYaml(base(), "version", "99"); }, {path("other_version"), "version"});
  row("not_yaml", Binary(), {path("not_yaml")});
  row("csv_instead", Text("frame,t_ms,x_cm,y_cm,z_cm\n1,0,1,2,3\n"), {path("csv_instead")});
  // Cut inside a [ ... ] sequence: a file cut at a line end is a shorter valid file.
  row("truncated", [base] { return TruncateYaml(base()); }, {path("truncated")});
  if (unknown_keys_rejected) {
    row("unknown_key", [base] { return base() + "no_such_key_typo: 3\n"; }, {path("unknown_key"), "no_such_key_typo"});
  } else {  // stereo.yml is an interchange file other tools add keys to
    row("unknown_key_accepted", [base] { return base() + "no_such_key_typo: 3\n"; }, {}, 0);
  }
  row("text_in_number", [=] { return SetYaml(base(), number_key, "twelve"); }, {path("text_in_number"), number_path});
  row("nan_number", [=] { return SetYaml(base(), number_key, ".nan"); }, {path("nan_number"), number_path});
  row("huge_number", [=] { return SetYaml(base(), number_key, "1e308"); }, {path("huge_number"), number_path});
  row("crlf_accepted", [base] { return Crlf(base()); }, {}, 0);
}

// A path that cannot be written: below a regular file.
const char* const kUnwritableFile = "{C}/plainfile/sub/out";
Case Unwritable(const std::string& name, const std::string& args) {
  return {name, args, {{"plainfile", Text("x")}}, {"{C}/plainfile"}, 1};
}

Table Simulate() {
  Table t{"simulate", "{C}/out", true, {}};
  auto& r = t.cases;
  const std::string run = "simulate --throws 2 --seed 1 --out {OUT} ";
  ParamRows(r, "config_", [] { return Src("configs/paper-scenario.yml"); }, run + "--config {IN}", "pixel_sd_px",
            "noise.pixel_sd_px", "scenario.yml");
  r.push_back({"config_wrong_distortion_size",
               run + "--config {C}/s.yml",
               {{"s.yml", Yml("configs/paper-scenario.yml",
                              [](const std::string& s) {
                                return Replace(s, "distortion: [ -0.12, 0.08, 0.0005, -0.0003, 0.0 ]",
                                               "distortion: [ -0.12, 0.08 ]");
                              })}},
               {"{C}/s.yml", "cameras.left.distortion"}});
  r.push_back({"config_missing", run + "--config {C}/none.yml", {}, {"{C}/none.yml"}});
  r.push_back(Unwritable("out_unwritable", "simulate --throws 2 --config {S}/configs/paper-scenario.yml --out " +
                                               std::string(kUnwritableFile)));
  // The closed loop reads a parameter folder.
  const std::string strike = run + "--config {S}/configs/paper-scenario.yml --strike --predictor physics --params ";
  r.push_back({"params_missing_robot",
               strike + "{C}/p",
               {{"p/fuzzy.yml", [] { return Fx("params/fuzzy.yml"); }},
                {"p/regressors.yml", [] { return Fx("params/regressors.yml"); }}},
               {"{C}/p/robot.yml"}});
  r.push_back({"params_robot_other_version",
               strike + "{C}/p",
               {{"p/fuzzy.yml", [] { return Fx("params/fuzzy.yml"); }},
                {"p/regressors.yml", [] { return Fx("params/regressors.yml"); }},
                {"p/robot.yml", [] { return SetYaml(Fx("params/robot.yml"), "version", "2"); }}},
               {"{C}/p/robot.yml", "version"}});
  r.push_back({"params_fuzzy_is_robot",
               strike + "{C}/p",
               {{"p/fuzzy.yml", [] { return Fx("params/robot.yml"); }},
                {"p/regressors.yml", [] { return Fx("params/regressors.yml"); }},
                {"p/robot.yml", [] { return Fx("params/robot.yml"); }}},
               {"{C}/p/fuzzy.yml", "format"}});
  return t;
}

Table StereoCalibrate() {
  Table t{"stereo-calibrate", "{C}/stereo.yml", false, {}};
  auto& r = t.cases;
  const std::string board = " --board-cols 9 --board-rows 6 --square-cm 4 --min-pairs 3 --out {OUT}";
  const std::string list = "stereo-calibrate --list {C}/list.xml" + board;
  auto xml = [](const std::string& items) {
    return Text("<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n" + items + "\n</imagelist>\n</opencv_storage>\n");
  };
  const Make png = [] { return Fx("image.png"); };
  r.push_back({"list_empty", list, {{"list.xml", Text("")}}, {"{C}/list.xml"}});
  r.push_back({"list_not_xml", list, {{"list.xml", Binary()}}, {"{C}/list.xml"}});
  r.push_back({"list_truncated", list, {{"list.xml", Text("<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\na.png b.pn")}},
               {"{C}/list.xml"}});
  r.push_back({"list_no_imagelist", list,
               {{"list.xml", Text("<?xml version=\"1.0\"?>\n<opencv_storage>\n<images>a.png b.png</images>\n</opencv_storage>\n")}},
               {"{C}/list.xml", "imagelist"}});
  r.push_back({"list_odd_count", list, {{"list.xml", xml("a.png b.png c.png")}, {"a.png", png}, {"b.png", png}, {"c.png", png}},
               {"{C}/list.xml", "imagelist", "odd"}});
  r.push_back({"list_entry_missing", list, {{"list.xml", xml("a.png nothere.png")}, {"a.png", png}},
               {"{C}/list.xml", "entry 2", "nothere.png"}});
  r.push_back({"list_numbers", list, {{"list.xml", xml("1 2")}}, {"{C}/list.xml", "imagelist"}});
  r.push_back({"list_yaml_other_format", list, {{"list.xml", [] { return Src("configs/robot.yml"); }}},
               {"{C}/list.xml", "imagelist"}});
  r.push_back({"list_missing", "stereo-calibrate --list {C}/nolist.xml" + board, {}, {"{C}/nolist.xml"}});
  r.push_back({"image_is_text", list, {{"list.xml", xml("a.png b.png")}, {"a.png", Text("not an image\n")}, {"b.png", png}},
               {"{C}/a.png"}});
  r.push_back({"image_empty", list, {{"list.xml", xml("a.png b.png")}, {"a.png", Text("")}, {"b.png", png}}, {"{C}/a.png"}});
  r.push_back({"image_truncated_png", list,
               {{"list.xml", xml("a.png b.png")}, {"a.png", [] { return Fx("image.png").substr(0, 300); }}, {"b.png", png}},
               {"{C}/a.png", "truncated"}});
  r.push_back({"image_truncated_jpeg", list,
               {{"list.xml", xml("a.jpg b.png")}, {"a.jpg", Text(std::string("\xFF\xD8\xFF\xE0\x00\x10JFIF", 10))}, {"b.png", png}},
               {"{C}/a.jpg", "truncated"}});
  r.push_back({"images_without_board", list, {{"list.xml", xml("a.pgm b.pgm a.pgm b.pgm a.pgm b.pgm")},
                                              {"a.pgm", [] { return Fx("blank.pgm"); }}, {"b.pgm", [] { return Fx("blank.pgm"); }}},
               {"{C}/"}});
  r.push_back({"glob_no_match", "stereo-calibrate --left '{C}/l*.png' --right '{C}/r*.png'" + board, {}, {"{C}/l*.png"}});
  r.push_back({"glob_count_mismatch", "stereo-calibrate --left '{C}/l*.png' --right '{C}/r*.png'" + board,
               {{"l1.png", png}, {"l2.png", png}, {"r1.png", png}}, {"{C}/l*.png", "{C}/r*.png"}});
  r.push_back({"image_size_mismatch", list,
               {{"list.xml", xml("a.png b.pgm")}, {"a.png", png}, {"b.pgm", [] { return Fx("blank.pgm"); }}},
               {"{C}/"}});
  r.push_back({"world_image_not_image", list + " --world-left {C}/w.png --world-right {C}/w.png --world-origin-cm 0 0",
               {{"list.xml", xml("a.pgm b.pgm a.pgm b.pgm a.pgm b.pgm")}, {"a.pgm", [] { return Fx("blank.pgm"); }},
                {"b.pgm", [] { return Fx("blank.pgm"); }}, {"w.png", Text("text")}},
               {"{C}/"}});
  return t;
}

Table ExtractDataset() {
  Table t{"extract-dataset", "{C}/dataset.csv", false, {}};
  auto& r = t.cases;
  CsvLogRows(r, "positions_", "sim/positions.csv", "extract-dataset --out {OUT} --positions {IN}", "t_ms", "x_cm", "z_cm");
  r.push_back({"positions_huge_coordinates_accepted", "extract-dataset --out {OUT} --positions {C}/p.csv",
               {{"p.csv", Csv("sim/positions.csv", [](const std::string& s) {
                   std::string o = s;
                   for (int i = 0; i < 12; ++i) o = SetField(o, Measured() + i, "y_cm", "1e300");
                   return o;
                 })}},
               {}, 0});  // points nowhere near a ball's flight: rejected by the tracker's gates, not errors
  r.push_back({"positions_duplicate_frame", "extract-dataset --out {OUT} --positions {C}/p.csv",
               {{"p.csv", Csv("sim/positions.csv", [](const std::string& s) { return SetField(s, 3, "frame", "0"); })}},
               {"{C}/p.csv:3", "frame"}});
  const std::string det = "extract-dataset --out {OUT} --stereo {F}/sim/stereo.yml --detections ";
  CsvLogRows(r, "detections_", "sim/detections.csv", det + "{IN}", "t_ms", "lu", "rv");
  ParamRows(r, "stereo_", [] { return Fx("sim/stereo.yml"); },
            "extract-dataset --out {OUT} --detections {F}/sim/detections.csv --stereo {IN}", "image_width", "image_width", "stereo.yml", false);
  r.push_back({"stereo_wrong_matrix_size", "extract-dataset --out {OUT} --detections {F}/sim/detections.csv --stereo {C}/s.yml",
               {{"s.yml", [] {
                   return Replace(Fx("sim/stereo.yml"), "K1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [",
                                  "K1: !!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n   data: [ 1, 2, 3, 4, 5, 6 ]\nK1_unused: [");
                 }}},
               {"{C}/s.yml", "K1"}});
  r.push_back({"stereo_not_rotation", "extract-dataset --out {OUT} --detections {F}/sim/detections.csv --stereo {C}/s.yml",
               {{"s.yml", [] {
                   const std::string s = Fx("sim/stereo.yml");
                   const size_t at = s.find("data: [", s.find("\nR: !!opencv-matrix"));
                   return s.substr(0, at) + "data: [ 2., 0., 0., 0., 1., 0., 0., 0., 1. ]" + s.substr(s.find(']', at) + 1);
                 }}},
               {"{C}/s.yml", "R"}});
  ParamRows(r, "config_", [] { return Src("configs/extract-dataset.yml"); },
            "extract-dataset --out {OUT} --positions {F}/sim/positions.csv --config {IN}", "point",
            "features.point", "extract.yml");
  r.push_back({"video_not_video",
               "extract-dataset --out {OUT} --stereo {F}/sim/stereo.yml --left-video {C}/l.avi --right-video {C}/l.avi "
               "--timestamps {C}/ts.csv",
               {{"l.avi", Text("not a video")}, {"ts.csv", Text("frame,t_ms\n0,0\n1,16.7\n")}},
               {"{C}/l.avi"}});
  r.push_back({"positions_missing", "extract-dataset --out {OUT} --positions {C}/none.csv", {}, {"{C}/none.csv"}});
  r.push_back(Unwritable("out_unwritable",
                         "extract-dataset --positions {F}/sim/positions.csv --out " + std::string(kUnwritableFile) + ".csv"));
  return t;
}

Table FitPhysics() {
  Table t{"fit-physics", "{C}/physics.yml", false, {}};
  auto& r = t.cases;
  const std::string real = "data/real/mpi-launcher/";
  CsvLogRows(r, "positions_", "sim/positions.csv", "fit-physics --out {OUT} --every 5 --positions {IN}", "t_ms", "x_cm",
             "y_cm");
  const std::string pos = "fit-physics --out {OUT} --every 5 --positions {S}/" + real + "positions.csv --throws ";
  auto throws = [](std::function<std::string(const std::string&)> f) {
    return [f] { return f(FirstLines(Src("data/real/mpi-launcher/throws.csv"), 4)); };
  };
  r.push_back({"throws_missing_column", pos + "{C}/t.csv",
               {{"t.csv", throws([](const std::string& s) { return DropColumn(DropColumn(s, "t_last_ms"), "n_points"); })}},
               {"{C}/t.csv", "t_last_ms", "n_points"}});
  // A table that ends its flights by count (as the lfg recordings' does).
  const std::string lfg = "fit-physics --out {OUT} --every 5 --positions {S}/data/real/lfg-launcher/positions.csv --throws ";
  auto lfg_throws = [](std::function<std::string(const std::string&)> f) {
    return [f] { return f(FirstLines(Src("data/real/lfg-launcher/throws.csv"), 4)); };
  };
  r.push_back({"throws_n_points_fraction", lfg + "{C}/t.csv",
               {{"t.csv", lfg_throws([](const std::string& s) { return SetField(s, 2, "n_points", "2.5"); })}},
               {"{C}/t.csv:2", "n_points", "positive integer"}});
  r.push_back({"throws_n_points_nan", lfg + "{C}/t.csv",
               {{"t.csv", lfg_throws([](const std::string& s) { return SetField(s, 3, "n_points", "nan"); })}},
               {"{C}/t.csv:3", "n_points"}});
  r.push_back({"throws_text", pos + "{C}/t.csv", {{"t.csv", throws([](const std::string& s) { return SetField(s, 3, "t_first_ms", "soon"); })}},
               {"{C}/t.csv:3", "t_first_ms"}});
  r.push_back({"throws_reversed_interval", pos + "{C}/t.csv",
               {{"t.csv", throws([](const std::string& s) { return SetField(s, 2, "t_last_ms", "-5"); })}},
               {"{C}/t.csv:2", "t_last_ms"}});
  r.push_back({"throws_unknown_spin", pos + "{C}/t.csv",
               {{"t.csv", throws([](const std::string& s) { return SetField(s, 2, "spin", "sidespin"); })}},
               {"{C}/t.csv:2", "spin"}});
  r.push_back({"throws_header_only", pos + "{C}/t.csv", {{"t.csv", throws(HeaderOnly)}}, {"{C}/t.csv"}});
  r.push_back({"throws_nan", pos + "{C}/t.csv", {{"t.csv", throws([](const std::string& s) { return SetField(s, 2, "t_first_ms", "nan"); })}},
               {"{C}/t.csv:2", "t_first_ms"}});
  r.push_back({"positions_missing", "fit-physics --out {OUT} --positions {C}/none.csv", {}, {"{C}/none.csv"}});
  r.push_back(Unwritable("out_unwritable", "fit-physics --positions {S}/" + real + "positions.csv --throws {F}/throws3.csv --every 5 --out " +
                                               std::string(kUnwritableFile) + ".yml"));
  return t;
}

// Dataset rows shared by the commands that read a dataset (and its points file).
void DatasetRows(std::vector<Case>& r, const std::string& cmd_before, const std::string& cmd_after) {
  auto row = [&](const std::string& name, Make ds, std::vector<std::string> expect, int code = 1, bool points = true) {
    Case c{"dataset_" + name, cmd_before + " {C}/d.csv " + cmd_after, {{"d.csv", ds}}, expect, code};
    if (points) c.files.push_back({"d_points.csv", [] { return Fx("dataset_points.csv"); }});
    r.push_back(c);
  };
  const Make valid = [] { return Fx("dataset.csv"); };
  auto ds = [](std::function<std::string(const std::string&)> f) { return Csv("dataset.csv", f); };
  row("empty", Text(""), {"{C}/d.csv", "empty"});
  row("header_only", ds(HeaderOnly), {"{C}/d.csv"});
  row("missing_column", ds([](const std::string& s) { return DropColumn(s, "vy11"); }), {"{C}/d.csv:1", "vy11"});
  row("renamed_column", ds([](const std::string& s) { return RenameColumn(s, "z_hit", "zhit"); }), {"{C}/d.csv:1", "z_hit"});
  row("text_in_number", ds([](const std::string& s) { return SetField(s, 3, "z11", "high"); }), {"{C}/d.csv:3", "z11"});
  row("nan_required", ds([](const std::string& s) { return SetField(s, 4, "vz11", "nan"); }), {"{C}/d.csv:4", "vz11"});
  row("inf_required", ds([](const std::string& s) { return SetField(s, 4, "x_hit", "inf"); }), {"{C}/d.csv:4", "x_hit"});
  row("empty_required", ds([](const std::string& s) { return SetField(s, 2, "t11_ms", ""); }), {"{C}/d.csv:2", "t11_ms"});
  row("huge_value", ds([](const std::string& s) { return SetField(s, 3, "vy11", "1e308"); }), {"{C}/d.csv:3", "vy11"});
  row("duplicate_throw", ds([](const std::string& s) { return SetField(s, 3, "throw", "1"); }), {"{C}/d.csv:3", "throw"});
  row("unknown_spin", ds([](const std::string& s) { return SetField(s, 2, "spin", "sidespin"); }), {"{C}/d.csv:2", "spin"});
  row("truncated", ds([](const std::string& s) { return Truncate(s); }), {"{C}/d.csv:"});
  row("binary", Binary(), {"{C}/d.csv"});
  row("crlf_accepted", ds(Crlf), {}, 0);
  // The companion points file.
  auto pts = [&](const std::string& name, Make p, std::vector<std::string> expect) {
    r.push_back({"points_" + name, cmd_before + " {C}/d.csv " + cmd_after, {{"d.csv", valid}, {"d_points.csv", p}}, expect, 1});
  };
  auto pf = [](std::function<std::string(const std::string&)> f) { return Csv("dataset_points.csv", f); };
  pts("unsorted", pf([](const std::string& s) { return SwapLines(s, 3, 4); }), {"{C}/d_points.csv:3", "point"});
  pts("missing_column", pf([](const std::string& s) { return DropColumn(s, "z_cm"); }), {"{C}/d_points.csv:1", "z_cm"});
  pts("nan", pf([](const std::string& s) { return SetField(s, 5, "y_cm", "nan"); }), {"{C}/d_points.csv:5", "y_cm"});
  pts("text", pf([](const std::string& s) { return SetField(s, 5, "t_ms", "later"); }), {"{C}/d_points.csv:5", "t_ms"});
  pts("truncated", pf([](const std::string& s) { return Truncate(s); }), {"{C}/d_points.csv:"});
}

Table FitRegressors() {
  Table t{"fit-regressors", "{C}/regressors.yml", false, {}};
  auto& r = t.cases;
  const std::string opts = "--out {OUT} --min-throws 8 --folds 0 --test-fraction 0";
  DatasetRows(r, "fit-regressors --dataset", opts);
  r.push_back({"points_missing", "fit-regressors --dataset {C}/d.csv " + opts, {{"d.csv", [] { return Fx("dataset.csv"); }}},
               {"{C}/d_points.csv"}});
  ParamRows(r, "physics_", [] { return Fx("physics.yml"); },
            "fit-regressors --dataset {F}/dataset.csv " + opts + " --physics {IN}", "k_drag_per_m", "k_drag_per_m",
            "physics.yml");
  r.push_back({"dataset_missing", "fit-regressors --dataset {C}/none.csv " + opts, {}, {"{C}/none.csv"}});
  r.push_back({"too_few_throws", "fit-regressors --dataset {C}/d.csv " + opts,
               {{"d.csv", Csv("dataset.csv", [](const std::string& s) { return FirstLines(s, 6); })},
                {"d_points.csv", [] { return Fx("dataset_points.csv"); }}},
               {"{C}/d.csv", "--min-throws"}});
  r.push_back(Unwritable("out_unwritable", "fit-regressors --dataset {F}/dataset.csv --min-throws 8 --folds 0 --test-fraction 0 --out " +
                                               std::string(kUnwritableFile) + ".yml"));
  return t;
}

Table TuneFuzzy() {
  Table t{"tune-fuzzy", "{C}/fuzzy.yml", false, {}};
  auto& r = t.cases;
  const std::string base = "--robot {S}/configs/robot.yml --fuzzy {S}/configs/fuzzy-default.yml --iterations 2 --out {OUT}";
  DatasetRows(r, "tune-fuzzy --regressors {F}/regressors.yml --truth {F}/sim/truth.csv --dataset", base);
  const std::string full = "tune-fuzzy --regressors {F}/regressors.yml --truth {F}/sim/truth.csv --dataset {F}/dataset.csv "
                           "--iterations 2 --out {OUT} ";
  ParamRows(r, "regressors_", [] { return Fx("regressors.yml"); },
            "tune-fuzzy --truth {F}/sim/truth.csv --dataset {F}/dataset.csv " + base + " --regressors {IN}", "y_hp_cm", "y_hp_cm",
            "regressors.yml");
  r.push_back({"regressors_wrong_coef_count", "tune-fuzzy --truth {F}/sim/truth.csv --dataset {F}/dataset.csv " + base +
                                                  " --regressors {C}/r.yml",
               {{"r.yml", [] {
                   const std::string s = Fx("regressors.yml");
                   const size_t at = s.find("coef: [");
                   return s.substr(0, at) + "coef: [ 1, 2 ]" + s.substr(s.find(']', at) + 1);
                 }}},
               {"{C}/r.yml", "coef"}});
  ParamRows(r, "fuzzy_", [] { return Src("configs/fuzzy-default.yml"); },
            "tune-fuzzy --regressors {F}/regressors.yml --truth {F}/sim/truth.csv --dataset {F}/dataset.csv "
            "--robot {S}/configs/robot.yml --iterations 2 --out {OUT} --fuzzy {IN}",
            "range", "z_hp_cm.range", "fuzzy.yml");
  ParamRows(r, "robot_", [] { return Src("configs/robot.yml"); },
            "tune-fuzzy --regressors {F}/regressors.yml --truth {F}/sim/truth.csv --dataset {F}/dataset.csv "
            "--fuzzy {S}/configs/fuzzy-default.yml --iterations 2 --out {OUT} --robot {IN}",
            "hitting_plane_y_cm", "hitting_plane_y_cm", "robot.yml");
  r.push_back({"strike_other_format", full + "--robot {S}/configs/robot.yml --fuzzy {S}/configs/fuzzy-default.yml --strike {C}/s.yml",
               {{"s.yml", [] { return Src("configs/robot.yml"); }}}, {"{C}/s.yml", "format"}});
  r.push_back({"scenario_other_format", full + "--robot {S}/configs/robot.yml --fuzzy {S}/configs/fuzzy-default.yml --scenario {C}/s.yml",
               {{"s.yml", [] { return Src("configs/robot.yml"); }}}, {"{C}/s.yml", "format"}});
  const std::string truth = "tune-fuzzy --regressors {F}/regressors.yml --dataset {F}/dataset.csv " + base + " --truth ";
  r.push_back({"truth_missing_column", truth + "{C}/t.csv", {{"t.csv", Csv("sim/truth.csv", [](const std::string& s) { return DropColumn(s, "z_hit"); })}},
               {"{C}/t.csv:1", "z_hit"}});
  r.push_back({"truth_text", truth + "{C}/t.csv", {{"t.csv", Csv("sim/truth.csv", [](const std::string& s) { return SetField(s, 3, "vy_hit_cm_s", "fast"); })}},
               {"{C}/t.csv:3", "vy_hit_cm_s"}});
  r.push_back({"truth_nan", truth + "{C}/t.csv", {{"t.csv", Csv("sim/truth.csv", [](const std::string& s) { return SetField(s, 3, "z_hit", "nan"); })}},
               {"{C}/t.csv:3", "z_hit"}});
  r.push_back({"truth_empty", truth + "{C}/t.csv", {{"t.csv", Text("")}}, {"{C}/t.csv"}});
  r.push_back({"truth_truncated", truth + "{C}/t.csv", {{"t.csv", Csv("sim/truth.csv", [](const std::string& s) { return Truncate(s); })}},
               {"{C}/t.csv:"}});
  r.push_back(Unwritable("out_unwritable", "tune-fuzzy --regressors {F}/regressors.yml --truth {F}/sim/truth.csv --dataset {F}/dataset.csv "
                                           "--robot {S}/configs/robot.yml --fuzzy {S}/configs/fuzzy-default.yml --iterations 2 --out " +
                                               std::string(kUnwritableFile) + ".yml"));
  return t;
}

Table EvaluateDataset() {
  Table t{"evaluate-dataset", "{C}/predictions.csv", false, {}};
  auto& r = t.cases;
  const std::string opts = "--regressors {F}/regressors.yml --fuzzy {S}/configs/fuzzy-default.yml --predictions {OUT}";
  DatasetRows(r, "evaluate-dataset --dataset", opts);
  ParamRows(r, "regressors_", [] { return Fx("regressors.yml"); },
            "evaluate-dataset --dataset {F}/dataset.csv --predictions {OUT} --regressors {IN}", "y_hp_cm", "y_hp_cm",
            "regressors.yml");
  ParamRows(r, "fuzzy_", [] { return Src("configs/fuzzy-default.yml"); },
            "evaluate-dataset --dataset {F}/dataset.csv --regressors {F}/regressors.yml --predictions {OUT} --fuzzy {IN}",
            "range", "z_hp_cm.range", "fuzzy.yml");
  r.push_back({"regressors_paper_config_accepted",
               "evaluate-dataset --dataset {F}/dataset.csv --regressors {S}/configs/paper-regressors.yml --predictions {OUT}",
               {}, {}, 0});
  // The controller runs on the throws' points: without them, or with features that are not
  // the controller's (a dataset extracted with other settings), the run names the file.
  r.push_back({"points_missing", "evaluate-dataset --dataset {C}/d.csv " + opts, {{"d.csv", [] { return Fx("dataset.csv"); }}},
               {"{C}/d_points.csv"}});
  r.push_back({"dataset_other_extraction_settings", "evaluate-dataset --dataset {C}/d.csv " + opts,
               {{"d.csv", Csv("dataset.csv", [](const std::string& s) { return SetField(s, 2, "az_vy11", "5"); })},
                {"d_points.csv", [] { return Fx("dataset_points.csv"); }}},
               {"{C}/d.csv", "az_vy11", "extract config"}});
  r.push_back({"extract_config_missing", "evaluate-dataset --dataset {F}/dataset.csv --regressors {F}/regressors.yml "
               "--predictions {OUT} --extract-config {C}/nothere.yml", {}, {"{C}/nothere.yml"}});
  // --truth: the simulator's truth files, the join on frame1 and the scenario's model. Every
  // check runs before the predictions are written.
  const std::string with_truth = "evaluate-dataset --dataset {F}/dataset.csv " + opts + " --truth ";
  const Make frames = [] { return Fx("sim/truth_frames.csv"); };
  auto truth_dir = [&](const std::string& name, Make truth_csv, Make frames_csv, std::vector<std::string> expect) {
    Case c{name, with_truth + "{C}/t", {}, expect, 1};
    if (truth_csv) c.files.push_back({"t/truth.csv", truth_csv});
    if (frames_csv) c.files.push_back({"t/truth_frames.csv", frames_csv});
    r.push_back(c);
  };
  r.push_back({"truth_missing", with_truth + "{C}/nothere", {}, {"{C}/nothere"}});
  truth_dir("truth_missing_column", Csv("sim/truth.csv", [](const std::string& s) { return DropColumn(s, "z_hit"); }), frames,
            {"{C}/t/truth.csv:1", "z_hit"});
  truth_dir("truth_nan", Csv("sim/truth.csv", [](const std::string& s) { return SetField(s, 3, "z_hit", "nan"); }), frames,
            {"{C}/t/truth.csv:3", "z_hit"});
  truth_dir("truth_text", Csv("sim/truth.csv", [](const std::string& s) { return SetField(s, 2, "first_frame", "soon"); }),
            frames, {"{C}/t/truth.csv:2", "first_frame"});
  truth_dir("truth_unknown_spin", Csv("sim/truth.csv", [](const std::string& s) { return SetField(s, 2, "spin", "side"); }),
            frames, {"{C}/t/truth.csv:2", "spin"});
  truth_dir("truth_truncated", Csv("sim/truth.csv", [](const std::string& s) { return Truncate(s); }), frames,
            {"{C}/t/truth.csv:"});
  truth_dir("truth_frames_missing", [] { return Fx("sim/truth.csv"); }, nullptr, {"{C}/t/truth_frames.csv"});
  truth_dir("truth_frames_missing_column", [] { return Fx("sim/truth.csv"); },
            Csv("sim/truth_frames.csv", [](const std::string& s) { return DropColumn(s, "vx_cm_s"); }),
            {"{C}/t/truth_frames.csv:1", "vx_cm_s"});
  truth_dir("truth_frames_nan", [] { return Fx("sim/truth.csv"); },
            Csv("sim/truth_frames.csv", [](const std::string& s) { return SetField(s, 3, "y_cm", "nan"); }),
            {"{C}/t/truth_frames.csv:3", "y_cm"});
  truth_dir("truth_frames_other_throw", [] { return Fx("sim/truth.csv"); },
            Csv("sim/truth_frames.csv", [](const std::string& s) { return SetField(s, 2, "throw", "39"); }),
            {"{C}/t/truth_frames.csv", "throw 39"});
  auto joined = [&](const std::string& name, Make ds, std::vector<std::string> expect) {
    r.push_back({name, "evaluate-dataset --dataset {C}/d.csv " + opts + " --truth {F}/sim",
                 {{"d.csv", ds}, {"d_points.csv", [] { return Fx("dataset_points.csv"); }}}, expect, 1});
  };
  joined("dataset_frame1_in_no_truth_throw",
         Csv("dataset.csv", [](const std::string& s) { return SetField(s, 3, "frame1", "99999999"); }),
         {"{C}/d.csv:3", "frame1", "99999999", "{F}/sim/truth.csv"});
  joined("dataset_frame1_nan", Csv("dataset.csv", [](const std::string& s) { return SetField(s, 2, "frame1", "nan"); }),
         {"{C}/d.csv:2", "frame1"});
  joined("dataset_without_frame1", Csv("dataset.csv", [](const std::string& s) { return DropColumn(s, "frame1"); }),
         {"{C}/d.csv", "frame1"});
  r.push_back({"truth_csv_accepted", with_truth + "{F}/sim/truth.csv", {}, {}, 0});  // the file instead of its folder
  r.push_back({"scenario_other_format", with_truth + "{F}/sim --scenario {C}/s.yml", {{"s.yml", [] { return Src("configs/robot.yml"); }}},
               {"{C}/s.yml", "format"}});
  r.push_back({"scenario_other_plane", with_truth + "{F}/sim --scenario {C}/s.yml",
               {{"s.yml", Yml("configs/paper-scenario.yml", [](const std::string& s) { return SetYaml(s, "hitting_plane_y_cm", "-30"); })}},
               {"{C}/s.yml", "hitting_plane_y_cm"}});
  r.push_back({"scenario_without_truth", "evaluate-dataset --dataset {F}/dataset.csv " + opts + " --scenario {S}/configs/paper-scenario.yml",
               {}, {"--truth"}, 2});
  r.push_back(Unwritable("out_unwritable", "evaluate-dataset --dataset {F}/dataset.csv --regressors {F}/regressors.yml --predictions " +
                                               std::string(kUnwritableFile) + ".csv"));
  return t;
}

Table TuneDetector() {
  Table t{"tune-detector", "{C}/detector.yml", false, {}};
  auto& r = t.cases;
  const std::string video = "tune-detector --out {OUT} --left-video {C}/l.avi --right-video {C}/l.avi ";
  const std::string stereo = "--stereo {F}/sim/stereo.yml ";
  const Make not_video = Text("not a video");
  auto det = [](const std::string& extra) { return [extra] { return Src("configs/detector.yml") + extra; }; };
  r.push_back({"stereo_missing", video + "--stereo {C}/none.yml", {{"l.avi", not_video}}, {"{C}/none.yml"}});
  r.push_back({"stereo_other_format", video + "--stereo {S}/configs/robot.yml", {{"l.avi", not_video}},
               {"{S}/configs/robot.yml", "format"}});
  r.push_back({"stereo_truncated", video + "--stereo {C}/s.yml",
               {{"l.avi", not_video}, {"s.yml", [] { return TruncateYaml(Fx("sim/stereo.yml")); }}}, {"{C}/s.yml"}});
  r.push_back({"detector_unknown_key", video + stereo + "--detector {C}/d.yml",
               {{"l.avi", not_video}, {"d.yml", det("no_such_key_typo: 3\n")}}, {"{C}/d.yml", "no_such_key_typo"}});
  r.push_back({"detector_other_version", video + stereo + "--detector {C}/d.yml",
               {{"l.avi", not_video}, {"d.yml", [] { return SetYaml(Src("configs/detector.yml"), "version", "99"); }}},
               {"{C}/d.yml", "version"}});
  r.push_back({"detector_unknown_background_model", video + stereo + "--detector {C}/d.yml",
               {{"l.avi", not_video}, {"d.yml", det("background:\n  model: mog2\n")}}, {"{C}/d.yml", "background.model"}});
  r.push_back({"detector_nan_threshold", video + stereo + "--detector {C}/d.yml",
               {{"l.avi", not_video}, {"d.yml", det("background:\n  threshold: .nan\n")}},
               {"{C}/d.yml", "background.threshold"}});
  r.push_back({"timestamps_without_t_ms", video + stereo + "--timestamps {C}/ts.csv",
               {{"l.avi", not_video}, {"ts.csv", Text("frame,time\n0,0\n1,16.7\n")}}, {"{C}/ts.csv", "t_ms"}});
  r.push_back({"video_not_video", video + stereo, {{"l.avi", not_video}}, {"{C}/l.avi", "cannot open"}});
  r.push_back({"folder_without_images", "tune-detector --out {OUT} --left-video {C}/d --right-video {C}/d " + stereo,
               {{"d/readme.txt", Text("no frames here")}}, {"{C}/d", "no images"}});
  r.push_back({"image_not_decodable", "tune-detector --out {OUT} --left-video {C}/d --right-video {C}/d " + stereo,
               {{"d/img_000000.png", Text("not a png")}}, {"{C}/d/img_000000.png", "not a decodable image"}});
  r.push_back({"stereo_not_given", "tune-detector --out {OUT} --left-video {C}/l.avi --right-video {C}/l.avi",
               {{"l.avi", not_video}}, {"--stereo"}, 2});
  r.push_back({"min_balls_zero", video + stereo + "--min-balls 0", {{"l.avi", not_video}}, {"--min-balls"}, 2});
  return t;
}

Table ExportFuzzy() {
  Table t{"export-fuzzy", "{C}/fll", true, {}};
  auto& r = t.cases;
  ParamRows(r, "fuzzy_", [] { return Src("configs/fuzzy-default.yml"); }, "export-fuzzy --out {OUT} --fuzzy {IN}", "range",
            "z_hp_cm.range", "fuzzy.yml");
  auto fz = [](const std::string& from, const std::string& to) {
    return [=] { return Replace(Src("configs/fuzzy-default.yml"), from, to); };
  };
  r.push_back({"set_not_trapezoid", "export-fuzzy --out {OUT} --fuzzy {C}/f.yml",
               {{"f.yml", fz("Z_ML: [ 15, 20, 20, 25 ]", "Z_ML: [ 15, 20, 25 ]")}}, {"{C}/f.yml", "Z_ML"}});
  r.push_back({"set_unordered", "export-fuzzy --out {OUT} --fuzzy {C}/f.yml",
               {{"f.yml", fz("Z_ML: [ 15, 20, 20, 25 ]", "Z_ML: [ 25, 20, 20, 15 ]")}}, {"{C}/f.yml", "Z_ML"}});
  r.push_back({"set_nan", "export-fuzzy --out {OUT} --fuzzy {C}/f.yml",
               {{"f.yml", fz("Z_ML: [ 15, 20, 20, 25 ]", "Z_ML: [ 15, .nan, 20, 25 ]")}}, {"{C}/f.yml", "Z_ML"}});
  r.push_back({"range_reversed", "export-fuzzy --out {OUT} --fuzzy {C}/f.yml",
               {{"f.yml", fz("range: [ 10, 40 ]", "range: [ 40, 10 ]")}}, {"{C}/f.yml", "z_hp_cm.range"}});
  r.push_back({"fuzzy_missing", "export-fuzzy --out {OUT} --fuzzy {C}/none.yml", {}, {"{C}/none.yml"}});
  r.push_back(Unwritable("out_unwritable", "export-fuzzy --fuzzy {S}/configs/fuzzy-default.yml --out " + std::string(kUnwritableFile)));
  return t;
}

Table Replay() {
  Table t{"replay", "{C}/replay.csv", false, {}};
  auto& r = t.cases;
  CsvLogRows(r, "positions_", "sim/positions.csv", "replay --params {F}/params --out {OUT} --positions {IN}", "t_ms", "x_cm", "z_cm");
  CsvLogRows(r, "detections_", "sim/detections.csv", "replay --params {F}/params --out {OUT} --detections {IN}", "t_ms", "lu", "rv");
  auto params = [](const std::string& name, const std::string& file, Make content, std::vector<std::string> expect) {
    Case c{name, "replay --positions {F}/sim/positions.csv --out {OUT} --params {C}/p", {}, expect, 1};
    for (const char* f : {"regressors.yml", "fuzzy.yml", "robot.yml", "stereo.yml"})
      if (file != f) c.files.push_back({std::string("p/") + f, [f] { return Fx(std::string("params/") + f); }});
    if (content) c.files.push_back({"p/" + file, content});
    return c;
  };
  r.push_back(params("params_missing_regressors", "regressors.yml", nullptr, {"{C}/p/regressors.yml"}));
  r.push_back(params("params_missing_fuzzy", "fuzzy.yml", nullptr, {"{C}/p/fuzzy.yml"}));
  r.push_back(params("params_regressors_other_version", "regressors.yml",
                     [] { return SetYaml(Fx("params/regressors.yml"), "version", "7"); }, {"{C}/p/regressors.yml", "version"}));
  r.push_back(params("params_fuzzy_is_robot", "fuzzy.yml", [] { return Fx("params/robot.yml"); }, {"{C}/p/fuzzy.yml", "format"}));
  r.push_back(params("params_robot_truncated", "robot.yml", [] { return Truncate(Fx("params/robot.yml"), 0.5); }, {"{C}/p/robot.yml"}));
  r.push_back(params("params_plane_disagrees", "robot.yml",
                     [] { return SetYaml(Fx("params/robot.yml"), "hitting_plane_y_cm", "-30"); }, {"{C}/p/", "hitting_plane_y_cm"}));
  r.push_back(params("params_stereo_wrong_size", "stereo.yml",
                     [] {
                       return Replace(Fx("params/stereo.yml"), "T: !!opencv-matrix\n   rows: 3", "T: !!opencv-matrix\n   rows: 2");
                     },
                     {"{C}/p/stereo.yml"}));
  r.push_back({"params_missing_folder", "replay --positions {F}/sim/positions.csv --out {OUT} --params {C}/nothere", {}, {"{C}/nothere"}});
  r.push_back({"detections_without_stereo", "replay --detections {F}/sim/detections.csv --out {OUT} --params {C}/p",
               {{"p/regressors.yml", [] { return Fx("params/regressors.yml"); }},
                {"p/fuzzy.yml", [] { return Fx("params/fuzzy.yml"); }},
                {"p/robot.yml", [] { return Fx("params/robot.yml"); }}},
               {"{C}/p/stereo.yml"}});
  r.push_back(Unwritable("out_unwritable", "replay --positions {F}/sim/positions.csv --params {F}/params --out " +
                                               std::string(kUnwritableFile) + ".csv"));
  return t;
}

Table ImportRig() {
  Table t{"import-rig", "{C}/rig.yml", false, {}};
  auto& r = t.cases;
  const std::string cams = "{S}/data/real/lfg-launcher/cameras/";
  const std::string two = " --camera a=" + cams + "22276213_calibration.yaml --camera b=" + cams + "22276209_calibration.yaml";
  // The third camera from a broken copy of the bundled ROS calibration.
  auto ros = [&](const std::string& name, Make make, std::vector<std::string> expect, int code = 1) {
    r.push_back({name, "import-rig --out {OUT}" + two + " --camera c={C}/c.yaml", {{"c.yaml", make}}, expect, code});
  };
  const std::string calib = "data/real/lfg-launcher/cameras/22276216_calibration.yaml";
  auto edit = [calib](const std::string& from, const std::string& to) {
    return Yml(calib, [=](const std::string& s) { return Replace(s, from, to); });
  };
  ros("camera_empty", Text(""), {"{C}/c.yaml", "empty file"});
  ros("camera_binary", Binary(), {"{C}/c.yaml"});
  ros("camera_csv_instead", Text("frame,t_ms,x_cm,y_cm,z_cm\n1,0,1,2,3\n"), {"{C}/c.yaml"});
  ros("camera_truncated", Yml(calib, [](const std::string& s) { return s.substr(0, s.find("distortion_coefficients")); }),
      {"{C}/c.yaml", "distortion_coefficients: missing"});
  ros("camera_no_camera_matrix", edit("camera_matrix:", "kamera_matrix:"), {"{C}/c.yaml", "camera_matrix: missing"});
  ros("camera_matrix_short", edit("camera_matrix:\n  cols: 3", "camera_matrix:\n  cols: 2"), {"{C}/c.yaml", "camera_matrix"});
  ros("camera_text_in_number", edit("- 1292.87465", "- twelve"), {"{C}/c.yaml", "camera_matrix.data"});
  ros("camera_nan", edit("- 1292.87465", "- .nan"), {"{C}/c.yaml", "camera_matrix.data"});
  ros("camera_image_width_text", edit("image_width: 1280", "image_width: wide"), {"{C}/c.yaml", "image_width"});
  ros("camera_not_rotation", edit("- -0.6259404727743123", "- -1.6259404727743123"),
      {"{C}/c.yaml", "rotation_matrix"});
  ros("camera_no_translation", edit("translation:", "translation_typo:"), {"{C}/c.yaml", "translation: missing"});
  ros("camera_fisheye", Yml(calib, [](const std::string& s) { return SetYaml(s, "distortion_model", "equidistant"); }),
      {"{C}/c.yaml", "distortion_model"});
  ros("camera_crlf_accepted", Yml(calib, Crlf), {}, 0);
  r.push_back({"camera_missing", "import-rig --out {OUT}" + two + " --camera c={C}/none.yaml", {}, {"{C}/none.yaml"}});
  r.push_back({"one_camera", "import-rig --out {OUT} --camera a=" + cams + "22276213_calibration.yaml", {}, {"--camera"}});
  r.push_back({"name_twice", "import-rig --out {OUT}" + two + " --camera a=" + cams + "22276216_calibration.yaml", {},
               {"--camera", "'a'"}});
  r.push_back({"camera_at_one_place", "import-rig --out {OUT}" + two + " --camera c=" + cams + "22276213_calibration.yaml",
               {}, {"22276213_calibration.yaml", "within 1 cm"}});
  r.push_back({"world_from_source_reflection",
               "import-rig --out {OUT}" + two + " --world-from-source=\"-1 0 0 0 1 0 0 0 1 0 0 0\"", {}, {"--world-from-source"}});
  r.push_back({"world_from_source_eleven", "import-rig --out {OUT}" + two + " --world-from-source=\"1 0 0 0 1 0 0 0 1 0 0\"", {},
               {"--world-from-source", "12 numbers"}});
  r.push_back({"source_unit_unknown", "import-rig --out {OUT}" + two + " --source-unit furlong", {}, {"--source-unit"}});
  r.push_back({"time_offset_unknown_camera", "import-rig --out {OUT}" + two + " --time-offset z=3", {}, {"--time-offset", "'z'"}});
  r.push_back({"time_offset_nan", "import-rig --out {OUT}" + two + " --time-offset a=nan", {}, {"--time-offset", "a=nan"}});
  r.push_back(Unwritable("out_unwritable", "import-rig" + two + " --out " + std::string(kUnwritableFile) + ".yml"));
  return t;
}

}  // namespace

std::vector<Table> AllTables() {
  return {Simulate(), ImportRig(), StereoCalibrate(), ExtractDataset(), FitPhysics(), FitRegressors(),
          TuneFuzzy(), EvaluateDataset(), ExportFuzzy(), Replay(), TuneDetector()};
}

}  // namespace spinstrike::reliability
