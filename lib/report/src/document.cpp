// The report's content, as a tree of sections (report_model.h): every number
// shown from metrics.json carries the JSON pointer it came from, so that a
// test can check each against the file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>

#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/run_info.h"
#include "report_model.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace cagex::reporting {

std::string format_number(double v) {
  char buf[64];
  if (!std::isfinite(v)) return v != v ? "nan" : (v > 0 ? "inf" : "-inf");
  if (std::abs(v) < 1e15 && v == std::floor(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The date line of every document, "2026-12-18 15:04 UTC".
std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

namespace {

Cell header(const std::string& text) {
  Cell c;
  c.text = text;
  c.header = true;
  return c;
}
Cell text_cell(const std::string& text) {
  Cell c;
  c.text = text;
  return c;
}

// The cell showing metrics[pointer] of run k ("—" when the run has none).
Cell metric_cell(const std::vector<RunData>& runs, std::size_t k, const std::string& pointer) {
  Cell c;
  const json::json_pointer ptr(pointer);
  const json& m = runs[k].metrics;
  if (!m.contains(ptr) || m[ptr].is_null()) {
    c.text = "—";
    return c;
  }
  const json& v = m[ptr];
  c.metric = pointer;
  c.run = static_cast<int>(k);
  if (v.is_boolean())
    c.text = v.get<bool>() ? "yes" : "no";
  else if (v.is_number())
    c.text = format_number(v.get<double>());
  else if (v.is_string())
    c.text = v.get<std::string>();
  else {
    c.text = v.dump();
    c.metric.clear();
  }
  return c;
}

double cell_value(const Cell& c) {
  try {
    return std::stod(c.text);
  } catch (...) {
    return std::nan("");
  }
}

// Marks the smallest of the runs' values in cells [first, end) (lower is
// better); nothing when they are all the same or only one run has a value.
void mark_lowest(Row& row, std::size_t first) {
  int best = -1, with_value = 0;
  double lo = 0, hi = 0;
  for (std::size_t i = first; i < row.size(); ++i) {
    const double v = cell_value(row[i]);
    if (!std::isfinite(v)) continue;
    if (with_value == 0 || v < lo) {
      lo = v;
      best = static_cast<int>(i);
    }
    if (with_value == 0 || v > hi) hi = v;
    ++with_value;
  }
  if (with_value >= 2 && hi > lo) row[best].best = true;
}

// A row "label | value per run" of metrics at pointer; counts that are a
// problem when non-zero get the warning mark.
Row metric_row(const std::vector<RunData>& runs, const std::string& label,
               const std::string& pointer, bool lower_better = true, bool problem_count = false) {
  Row row{text_cell(label)};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Cell c = metric_cell(runs, k, pointer);
    if (problem_count && cell_value(c) > 0) c.warning = true;
    row.push_back(c);
  }
  if (lower_better && runs.size() > 1) mark_lowest(row, 1);
  return row;
}

bool any_value(const Row& row) {
  for (std::size_t i = 1; i < row.size(); ++i)
    if (!row[i].metric.empty()) return true;
  return false;
}

// A row is shown only when some run has a value in it.
void add_if_any(Table& t, Row r) {
  if (any_value(r)) t.rows.push_back(std::move(r));
}

Row run_header(const std::vector<RunData>& runs, const std::string& first) {
  Row row{header(first)};
  for (const RunData& r : runs) row.push_back(header(r.label));
  return row;
}

std::size_t max_targets(const std::vector<RunData>& runs) {
  std::size_t n = 0;
  for (const RunData& r : runs) n = std::max(n, r.metrics["targets"].size());
  return n;
}

Block table_block(Table t) {
  Block b;
  b.kind = Block::Kind::Table;
  b.table = std::move(t);
  return b;
}
Block paragraph(const std::string& text, Block::Kind kind = Block::Kind::Paragraph) {
  Block b;
  b.kind = kind;
  b.text = text;
  return b;
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

Section summary_section(const std::vector<RunData>& runs) {
  Section s{"summary", "Summary", {}, false};
  bool any = false;
  for (const RunData& r : runs)
    for (const auto& w : r.metrics["warnings"]) {
      s.blocks.push_back(
          paragraph((runs.size() > 1 ? r.label + ": " : std::string()) +
                        "Warning: " + (w.is_string() ? w.get<std::string>() : w.dump()),
                    Block::Kind::Warning));
      any = true;
    }
  if (!any)
    s.blocks.push_back(
        paragraph("The run reported no warnings: no points outside the cage, no "
                  "self-intersecting deformed cage, no inverted faces."));
  for (const RunData& r : runs)
    for (const std::string& n : r.notes) s.blocks.push_back(paragraph("Not shown: " + n));
  return s;
}

Section inputs_section(const std::vector<RunData>& runs) {
  Section s{"inputs", "Inputs", {}, false};
  Table t;
  t.full_width = true;
  t.caption =
      "The validation report of each input (cagex info): counts, face types, components and "
      "boundary.";
  Row h;
  if (runs.size() > 1) h.push_back(header("Run"));
  for (const char* c : {"Input", "File", "Vertices", "Faces", "Triangles", "Quads",
                        "Polygons (5+ corners)", "Components", "Boundary loops", "Closed", "Genus"})
    h.push_back(header(c));
  t.rows.push_back(h);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const json& m = runs[k].metrics;
    if (!m.contains("inputs")) {
      Row row;
      if (runs.size() > 1) row.push_back(text_cell(runs[k].label));
      row.push_back(text_cell("(not recorded by this run's cagex)"));
      t.rows.push_back(row);
      continue;
    }
    std::vector<std::pair<std::string, std::string>> roles = {{"S0", "/inputs/s0"},
                                                              {"S1", "/inputs/s1"}};
    for (std::size_t i = 0; i < m["inputs"]["targets"].size(); ++i)
      roles.push_back(
          {m["inputs"]["targets"].size() > 1 ? "T0 (target " + std::to_string(i) + ")" : "T0",
           "/inputs/targets/" + std::to_string(i)});
    for (const auto& [role, ptr] : roles) {
      Row row;
      if (runs.size() > 1) row.push_back(text_cell(runs[k].label));
      row.push_back(text_cell(role));
      Cell f = text_cell(file_name(m[json::json_pointer(ptr + "/file")].get<std::string>()));
      row.push_back(f);
      for (const char* key : {"vertices", "faces", "triangles", "quads", "polygons", "components",
                              "boundary_loops", "closed", "genus"})
        row.push_back(metric_cell(runs, k, ptr + "/" + key));
      t.rows.push_back(row);
    }
  }
  s.blocks.push_back(table_block(t));
  return s;
}

std::string parameter_text(const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return format_number(v.get<double>());
  if (v.is_string()) return v.get<std::string>().empty() ? "—" : v.get<std::string>();
  if (v.is_array()) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : " ") + parameter_text(x);
    return out;
  }
  return v.dump();
}

Section parameters_section(const std::vector<RunData>& runs) {
  Section s{"parameters", "Parameters", {}, false};
  Table t;
  t.caption =
      "Every parameter of the run, from the parameter table (cagex run --help); values that differ "
      "from "
      "the default are marked.";
  Row h{header("Parameter"), header("Key"), header("Default")};
  for (const RunData& r : runs)
    h.push_back(header(runs.size() > 1 ? r.label : std::string("Value")));
  t.rows.push_back(h);
  for (const ParameterInfo& info : parameter_table()) {
    const json def = parameter_default(info);
    Row row{text_cell(info.label.empty() ? info.key : info.label), text_cell(info.key),
            text_cell(parameter_text(def))};
    row[2].default_of = info.key;
    std::string pointer = "/params/" + info.key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const json v = get_parameter(runs[k].params, info.key);
      Cell c = text_cell(parameter_text(v));
      // Scalars are checked against metrics.json; the matrix and paths are shown as read.
      if (!v.is_array() && !(v.is_string() && v.get<std::string>().empty()) &&
          runs[k].metrics.contains(json::json_pointer(pointer))) {
        c.metric = pointer;
        c.run = static_cast<int>(k);
      }
      c.changed = v != def;
      row.push_back(c);
    }
    t.rows.push_back(row);
  }
  s.blocks.push_back(table_block(t));
  return s;
}

Section times_section(const std::vector<RunData>& runs) {
  Section s{"times", "Stage times", {}, false};
  Table t;
  t.caption = "Wall seconds per stage (metrics.json stage_seconds; reading the inputs apart).";
  t.rows.push_back(run_header(runs, "Stage"));
  std::vector<std::string> stages;
  for (const RunData& r : runs)
    for (const auto& [name, v] : r.metrics["stage_seconds"].items())
      if (std::find(stages.begin(), stages.end(), name) == stages.end()) stages.push_back(name);
  // In the pipeline's order.
  const std::vector<std::string> order = {
      "align",    "cage",     "coordinates_source", "fit", "coordinates_target",
      "transfer", "optimize", "interpolate"};
  std::stable_sort(stages.begin(), stages.end(), [&](const std::string& a, const std::string& b) {
    auto ia = std::find(order.begin(), order.end(), a) - order.begin();
    auto ib = std::find(order.begin(), order.end(), b) - order.begin();
    return ia < ib;
  });
  t.rows.push_back(metric_row(runs, "read inputs", "/read_seconds"));
  for (const std::string& st : stages)
    t.rows.push_back(metric_row(runs, st, "/stage_seconds/" + st));
  t.rows.push_back(metric_row(runs, "total (stages)", "/total_seconds"));
  s.blocks.push_back(table_block(t));
  return s;
}

Section cage_section(const std::vector<RunData>& runs) {
  Section s{"cage", "Cage, fit and checks", {}, false};
  Table t;
  t.caption =
      "The rest cage and its checks, the fit (Eq. 4) and, per target, the checks of paper Fig. 18; "
      "a "
      "non-zero problem count is highlighted.";
  t.rows.push_back(run_header(runs, ""));
  auto add = [&t](Row r) { add_if_any(t, std::move(r)); };
  add(metric_row(runs, "cage kind", "/cage/kind", false));
  add(metric_row(runs, "cage vertices", "/cage/vertices", false));
  add(metric_row(runs, "cage faces", "/cage/faces", false));
  add(metric_row(runs, "cage scale (enlargement)", "/cage/scale", false));
  add(metric_row(runs, "rest cage self-intersecting face pairs", "/cage/self_intersections", true,
                 true));
  add(metric_row(runs, "points of S0 outside the cage", "/cage/outside_source", true, true));
  add(metric_row(runs, "fit mode", "/fit/mode", false));
  add(metric_row(runs, "fit regulariser", "/fit/regularizer", false));
  add(metric_row(runs, "fit lambda^2", "/fit/lambda2", false));
  add(metric_row(runs, "fit rank of A^T A", "/fit/rank", false));
  add(metric_row(runs, "fit rank deficient", "/fit/rank_deficient", false));
  add(metric_row(runs, "fit rcond", "/fit/rcond", false));
  add(metric_row(runs, "fit Gauss-Newton iterations", "/fit/iterations", false));
  add(metric_row(runs, "largest cage displacement / diagonal",
                 "/fit/max_cage_displacement_relative", false));
  const std::size_t nt = max_targets(runs);
  for (std::size_t i = 0; i < nt; ++i) {
    const std::string p = "/targets/" + std::to_string(i),
                      pre = nt > 1 ? "target " + std::to_string(i) + ": " : "";
    add(metric_row(runs, pre + "points of T0 outside the cage",
                   "/cage/outside_targets/" + std::to_string(i), true, true));
    add(metric_row(runs, pre + "deformed-cage self-intersections",
                   p + "/deformed_cage_self_intersections", true, true));
    add(metric_row(runs, pre + "inverted faces of T1", p + "/inverted_faces", true, true));
    add(metric_row(runs, pre + "inverted faces of T_op", p + "/optimize/inverted_faces", true,
                   true));
  }
  s.blocks.push_back(table_block(t));
  return s;
}

Section metrics_section(const std::vector<RunData>& runs) {
  Section s{"metrics", "Metrics", {}, false};
  Table t;
  t.caption =
      "Errors are distances to the reference answer divided by its bounding-box diagonal (RMS, "
      "max, and "
      "RMS with the mean offset removed); lower is better" +
      std::string(runs.size() > 1 ? "; the better run is marked." : ".");
  t.rows.push_back(run_header(runs, "Measure"));
  auto add = [&t](Row r) { add_if_any(t, std::move(r)); };
  const std::size_t nt = max_targets(runs);
  for (std::size_t i = 0; i < nt; ++i) {
    const std::string p = "/targets/" + std::to_string(i),
                      pre = nt > 1 ? "target " + std::to_string(i) + ": " : "";
    for (const auto& [key, what] :
         std::vector<std::pair<std::string, std::string>>{{"reference", "T1"},
                                                          {"reference_optimized", "T_op"},
                                                          {"do_nothing", "T0 (do nothing)"}}) {
      add(metric_row(runs, pre + "error of " + what + ", RMS", p + "/" + key + "/rms"));
      add(metric_row(runs, pre + "error of " + what + ", max", p + "/" + key + "/max"));
      add(metric_row(runs, pre + "error of " + what + ", RMS without the mean offset",
                     p + "/" + key + "/rms_offset_removed"));
    }
    add(metric_row(runs, pre + "detail loss before (T1), mean",
                   p + "/optimize/detail_loss_mean_before"));
    add(metric_row(runs, pre + "detail loss before (T1), max",
                   p + "/optimize/detail_loss_max_before"));
    add(metric_row(runs, pre + "detail loss after (T_op), mean",
                   p + "/optimize/detail_loss_mean_after"));
    add(metric_row(runs, pre + "detail loss after (T_op), max",
                   p + "/optimize/detail_loss_max_after"));
    add(metric_row(runs, pre + "detail optimisation iterations", p + "/optimize/iterations",
                   false));
    add(metric_row(runs, pre + "edge-length deviation along the path, mean",
                   p + "/interpolation/edge_length_deviation_mean"));
    add(metric_row(runs, pre + "edge-length deviation along the path, max",
                   p + "/interpolation/edge_length_deviation_max"));
    add(metric_row(runs, pre + "inverted faces of T1", p + "/inverted_faces", true, true));
    add(metric_row(runs, pre + "inverted faces of T_op", p + "/optimize/inverted_faces", true,
                   true));
  }
  add(metric_row(runs, "fit residual RMS / S1 diagonal", "/fit/residual_relative"));
  add(metric_row(runs, "fit residual of the full map / S1 diagonal",
                 "/fit/full_map_residual_relative"));
  add(metric_row(runs, "total seconds (stages)", "/total_seconds"));
  s.blocks.push_back(table_block(t));
  return s;
}

const std::map<std::string, std::string>& stage_captions() {
  static const std::map<std::string, std::string> c = {
      {"sources",
       "Sources: S0 with the rest cage (blue) and S1 with the fitted, deformed cage (red), both "
       "aligned "
       "onto T0."},
      {"target_cage", "The target T0 inside the rest cage."},
      {"transfer", "Transfer: T0, and T1 inside the deformed cage (paper Eq. 4)."},
      {"optimized", "Detail optimisation (paper Eq. 5): T1 and T_op."},
      {"frames", "Filmstrip of the interpolated frames from T0 to the result (paper Eq. 6)."}};
  return c;
}

Section stages_section(const std::vector<RunData>& runs, const Figures& fig) {
  Section s{"stages", "Stages", {}, true};
  s.blocks.push_back(
      paragraph("Every picture is seen from one fixed camera (the principal view of T0)" +
                std::string(runs.size() > 1 ? ", the same for every run." : ".")));
  for (const char* name : {"sources", "target_cage", "transfer", "optimized", "frames"})
    for (std::size_t k = 0; k < fig.stages.size(); ++k)
      for (const auto& [stage, pic] : fig.stages[k])
        if (stage == name) {
          Block b;
          b.kind = Block::Kind::Pictures;
          b.pictures = {pic};
          b.text =
              (runs.size() > 1 ? runs[k].label + ": " : std::string()) + stage_captions().at(stage);
          s.blocks.push_back(b);
        }
  return s;
}

const std::map<std::string, std::string>& map_descriptions() {
  static const std::map<std::string, std::string> d = {
      {"mean_curvature",
       "Mean curvature H per vertex (cotangent Laplacian, Meyer et al. 2003), signed."},
      {"gaussian_curvature",
       "Gaussian curvature K per vertex (angle deficit over the mixed area)."},
      {"area_log2_ratio", "Area distortion per face: log2 of the area ratio to T0 (0: unchanged)."},
      {"conformal_distortion",
       "Conformal (angle) distortion per face: s1/s2 of the deformation gradient (1: none)."},
      {"edge_length_change",
       "Edge-length change per vertex: l/l0 - 1 of the incident edge that changed most."},
      {"inverted", "Inverted (folded) faces, red."},
      {"detail_loss", "Detail loss per vertex: | |L x| - |L x0| | against T0."},
      {"reference_error",
       "Error to the reference per vertex: distance over the reference's bounding-box diagonal."},
      {"branch_difference",
       "Difference between the runs per vertex: distance of each run's result to the first "
       "run's, over the first result's bounding-box diagonal."}};
  return d;
}

Section maps_section(const std::vector<RunData>& runs, const Figures& fig) {
  Section s{"maps", "Colour maps", {}, true};
  const std::string of = runs.front().result_name;
  s.blocks.push_back(paragraph(
      "The colour maps of " + of + " (T_op after the detail optimisation, else T1) against T0" +
      (runs.size() > 1 ? ", every run on one shared range" : std::string()) +
      ". Each histogram counts the values over the range shown (values beyond it in the end bins); "
      "the mean, "
      "median, 95th percentile and max are of all values, computed by the report from the run's "
      "meshes."));
  for (const auto& [map_name, pictures] : fig.maps) {
    // (A lambda cannot capture a structured binding before C++20: clang refuses it.)
    const std::string& name = map_name;
    const auto range_it = std::find_if(fig.ranges.begin(), fig.ranges.end(),
                                       [&](auto& r) { return r.first == name; });
    std::string title = name;
    for (const RunData& r : runs)
      for (const MapData& m : r.maps)
        if (m.map.name == name) title = m.map.title;
    Block b;
    b.kind = Block::Kind::Pictures;
    for (const Picture& p : pictures)
      if (!p.file.empty()) b.pictures.push_back(p);
    // One run: the histogram beside the map; several: under the maps (one
    // series per run), as large as a map.
    Block hist;
    hist.kind = Block::Kind::Pictures;
    for (const auto& [hname, hp] : fig.histograms)
      if (hname == name) (runs.size() > 1 ? hist : b).pictures.push_back(hp);
    b.text = map_descriptions().at(name);
    if (range_it != fig.ranges.end())
      b.text += " Range shown: [" + format_number(range_it->second.min) + ", " +
                format_number(range_it->second.max) + "].";
    if (!hist.pictures.empty()) {
      hist.text = "Histogram of " + title + ", the runs on one range.";
      s.blocks.push_back(b);
      s.blocks.push_back(hist);
    } else {
      s.blocks.push_back(b);
    }
    Table t;
    if (name == "inverted") {
      t.rows.push_back(run_header(runs, ""));
      const std::string ptr =
          of == "T_op" ? "/targets/0/optimize/inverted_faces" : "/targets/0/inverted_faces";
      t.rows.push_back(metric_row(runs, "inverted faces of " + of, ptr, true, true));
    } else {
      Row head{header("")};
      for (const char* c : {"count", "mean", "median", "95th percentile", "max"})
        head.push_back(header(c));
      t.rows.push_back(head);
      for (const RunData& r : runs)
        for (const MapData& m : r.maps) {
          if (m.map.name != name) continue;
          Row row{text_cell(runs.size() > 1 ? r.label : of)};
          const std::pair<const char*, double> vals[] = {{"count", double(m.stats.count)},
                                                         {"mean", m.stats.mean},
                                                         {"median", m.stats.median},
                                                         {"p95", m.stats.p95},
                                                         {"max", m.stats.max}};
          for (const auto& [stat, v] : vals) {
            Cell c = text_cell(format_number(v));
            c.stat = stat;
            c.run = static_cast<int>(&r - runs.data());
            row.push_back(c);
          }
          t.rows.push_back(row);
        }
    }
    s.blocks.push_back(table_block(t));
  }
  return s;
}

std::string run_line(const RunData& r, bool several) {
  std::string line = several ? r.label + ": " : std::string("Run: ");
  const json& m = r.metrics;
  if (!m.contains("run"))
    return line + "made by a cagex without run information (date, machine not recorded)";
  const json& ri = m["run"];
  line += ri.value("date", std::string("?")) + ", " + ri.value("program", std::string("cagex")) +
          " " + ri.value("version", std::string("?"));
  if (ri.contains("machine")) {
    const json& mc = ri["machine"];
    const std::string cpu = mc.value("cpu", std::string());
    const int threads = mc.value("threads", 0);
    line += "; machine: " + (cpu.empty() ? std::string("CPU unknown") : cpu) + ", " +
            std::to_string(mc.value("cores", 0)) + " hardware threads, " +
            (threads == 0 ? std::string("all used") : std::to_string(threads) + " used");
  }
  return line;
}

}  // namespace

Document build_document(const std::vector<RunData>& runs, const Figures& figures,
                        const ReportOptions& options) {
  Document doc;
  std::string names;
  for (const RunData& r : runs) names += (names.empty() ? "" : " vs ") + r.label;
  doc.title = options.title.empty() ? "Cage Explorer report: " + names : options.title;
  doc.lines.push_back("Made " + utc_now() + " by cagex report " + program_version() + ".");
  for (const RunData& r : runs) doc.lines.push_back(run_line(r, runs.size() > 1));
  doc.sections.push_back(summary_section(runs));
  doc.sections.push_back(inputs_section(runs));
  doc.sections.push_back(metrics_section(runs));
  doc.sections.push_back(cage_section(runs));
  doc.sections.push_back(times_section(runs));
  doc.sections.push_back(parameters_section(runs));
  doc.sections.push_back(stages_section(runs, figures));
  doc.sections.push_back(maps_section(runs, figures));
  return doc;
}

}  // namespace cagex::reporting
