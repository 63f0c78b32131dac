// Project files, metrics.json and the atomic output folder of `cagex run`.
#include "cagex/pipeline/project.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>
#include <system_error>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/run_info.h"

namespace cagex {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string rel(const fs::path& p, const fs::path& base) {
  if (p.empty()) return "";
  if (base.empty()) return p.generic_string();
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  const fs::path b = fs::absolute(base, ec);
  const fs::path r = abs.lexically_normal().lexically_relative(b.lexically_normal());
  return r.empty() ? abs.generic_string() : r.generic_string();
}

fs::path unrel(const std::string& s, const fs::path& base) {
  if (s.empty()) return {};
  const fs::path p(s);
  return p.is_absolute() || base.empty() ? p : (base / p).lexically_normal();
}

template <class T>
void get_if(const json& j, const char* key, T& out, const std::string& file) {
  if (!j.contains(key)) return;
  try {
    out = j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw Error(ErrorKind::ParseError, file + ": key '" + key + "': " + e.what());
  }
}

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// The target's format when it can be written (and keeps the faces), else OBJ.
std::string output_extension(const fs::path& input, const SurfaceMesh& mesh) {
  const std::string e = lower_ext(input);
  if (e == ".obj" || e == ".off" || e == ".ply") return e;
  if (e == ".stl" && mesh.is_triangle_mesh()) return e;
  return ".obj";
}

json reference_json(const ReferenceError& e) {
  return {{"rms", e.rms}, {"max", e.max}, {"rms_offset_removed", e.rms_offset_removed}};
}

// Sets j[a][b]... = v for the key path "a.b".
void put_path(json& j, const std::string& key, const json& v) {
  json* node = &j;
  std::size_t begin = 0;
  for (std::size_t dot; (dot = key.find('.', begin)) != std::string::npos; begin = dot + 1)
    node = &(*node)[key.substr(begin, dot - begin)];
  (*node)[key.substr(begin)] = v;
}

// The leaves of a project's parameter objects as key paths ("fit.weight").
void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, const json*>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it.value().is_object()) flatten(it.value(), key, out);
    else out.emplace_back(key, &it.value());
  }
}

// Version 1 project keys (before the parameter table) and their keys now.
const std::vector<std::pair<std::string, std::string>>& legacy_keys() {
  static const std::vector<std::pair<std::string, std::string>> keys = {
      {"coords", "coordinates.kind"},          {"harmonic_resolution", "coordinates.harmonic_resolution"},
      {"threads", "coordinates.threads"},      {"optimize", "detail.enabled"},
      {"omega", "detail.omega"},               {"frames", "interpolation.frames"},
      {"interp", "interpolation.method"}};
  return keys;
}

// "cage_correction": [{"vertex": 12, "offset": [dx, dy, dz]}, ...] (transfer.h).
json correction_json(const CageCorrection& correction) {
  json j = json::array();
  for (const CageVertexOffset& c : correction)
    j.push_back({{"vertex", c.vertex}, {"offset", {c.offset.x(), c.offset.y(), c.offset.z()}}});
  return j;
}

CageCorrection correction_from_json(const json& j, const std::string& file) {
  const std::string where = file + ": cage_correction";
  if (!j.is_array()) throw Error(ErrorKind::ParseError, where + ": a list of {\"vertex\", \"offset\"} expected");
  CageCorrection out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const json& e = j[k];
    const std::string entry = where + ": entry " + std::to_string(k);
    if (!e.is_object() || !e.contains("vertex") || !e.contains("offset") || e.size() != 2)
      throw Error(ErrorKind::ParseError, entry + ": an object with \"vertex\" and \"offset\" (only) expected");
    const json& v = e.at("vertex");
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 100000000)
      throw Error(ErrorKind::ParseError, entry + ": vertex must be a non-negative integer");
    const json& o = e.at("offset");
    if (!o.is_array() || o.size() != 3 || !o[0].is_number() || !o[1].is_number() || !o[2].is_number())
      throw Error(ErrorKind::ParseError, entry + ": offset must be three numbers [dx, dy, dz]");
    CageVertexOffset c;
    c.vertex = v.get<int>();
    c.offset = Eigen::Vector3d(o[0].get<double>(), o[1].get<double>(), o[2].get<double>());
    if (!c.offset.allFinite()) throw Error(ErrorKind::ParseError, entry + ": offset is not finite");
    for (const CageVertexOffset& d : out)
      if (d.vertex == c.vertex)
        throw Error(ErrorKind::ParseError, entry + ": vertex " + std::to_string(c.vertex) + " is listed twice");
    out.push_back(c);
  }
  return out;
}

const std::set<std::string>& path_keys() {
  static const std::set<std::string> keys = {"s0", "s1", "t0", "reference", "sequence_reference", "out"};
  return keys;
}

}  // namespace

json project_to_json(const PipelineParams& p, const fs::path& base) {
  json j;
  j["s0"] = rel(p.s0, base);
  if (p.s1_frames.empty()) {
    j["s1"] = rel(p.s1, base);
  } else {  // a sequence: every frame's file, in order
    j["s1"] = json::array();
    for (const auto& f : p.s1_frames) j["s1"].push_back(rel(f, base));
  }
  j["t0"] = json::array();
  for (const auto& t : p.t0) j["t0"].push_back(rel(t, base));
  j["reference"] = json::array();
  for (const auto& r : p.reference) j["reference"].push_back(rel(r, base));
  if (!p.sequence_reference.empty()) {
    j["sequence_reference"] = json::array();
    for (const auto& r : p.sequence_reference) j["sequence_reference"].push_back(rel(r, base));
  }
  j["out"] = rel(p.out, base);
  for (const ParameterInfo& info : parameter_table()) {
    json v = info.get(p);
    if (info.type == ParameterType::Path) v = rel(fs::path(v.get<std::string>()), base);
    put_path(j, info.key, v);
  }
  if (!p.cage_correction.empty()) j["cage_correction"] = correction_json(p.cage_correction);
  return j;
}

PipelineParams project_from_json(const json& j, const fs::path& base, const std::string& file) {
  if (!j.is_object()) throw Error(ErrorKind::ParseError, file + ": a project file is a JSON object");
  PipelineParams p;
  auto text = [&](const char* key) {
    if (!j.at(key).is_string()) throw Error(ErrorKind::ParseError, file + ": " + key + ": a path (string) expected");
    return j.at(key).get<std::string>();
  };
  if (j.contains("s0")) p.s0 = unrel(text("s0"), base);
  if (j.contains("s1") && j.at("s1").is_array()) {  // a sequence
    for (const auto& f : j.at("s1")) {
      if (!f.is_string()) throw Error(ErrorKind::ParseError, file + ": s1: a path (string) or a list of paths expected");
      p.s1_frames.push_back(unrel(f.get<std::string>(), base));
    }
    if (p.s1_frames.empty()) throw Error(ErrorKind::ParseError, file + ": s1: the list of frames is empty");
    p.s1 = p.s1_frames.front();
    if (p.s1_frames.size() == 1) p.s1_frames.clear();
  } else if (j.contains("s1")) {
    p.s1 = unrel(text("s1"), base);
  }
  if (j.contains("out")) p.out = unrel(text("out"), base);
  auto path_list = [&](const char* key, std::vector<fs::path>& out) {
    if (!j.contains(key)) return;
    std::vector<std::string> v;
    if (j.at(key).is_string()) v.push_back(j.at(key).get<std::string>());
    else get_if(j, key, v, file);
    for (const auto& x : v) out.push_back(unrel(x, base));
  };
  path_list("t0", p.t0);
  path_list("reference", p.reference);
  path_list("sequence_reference", p.sequence_reference);
  if (j.contains("cage_correction")) p.cage_correction = correction_from_json(j.at("cage_correction"), file);
  std::vector<std::pair<std::string, const json*>> leaves;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (path_keys().count(it.key()) || it.key() == "view" || it.key() == "version" ||
        it.key() == "cage_correction")
      continue;
    if (it.value().is_object()) flatten(it.value(), it.key(), leaves);
    else leaves.emplace_back(it.key(), &it.value());
  }
  // Every value goes through the parameter table's checks; a project's bad
  // value is a ParseError of the file.
  try {
    for (auto [key, value] : leaves) {
      // Version 1 wrote "omega": -1 for "the optimiser's default".
      if (key == "omega" && value->is_number() && value->get<double>() == -1.0) continue;
      for (const auto& [old_key, new_key] : legacy_keys())
        if (key == old_key) key = new_key;
      if (key == "align.flips") {  // version 1: [bool, bool, bool]
        if (!value->is_array() || value->size() != 3)
          throw Error(ErrorKind::ParseError, file + ": align.flips must have 3 entries");
        for (int k = 0; k < 3; ++k)
          set_parameter(p, "align.flip_axis_" + std::to_string(k + 1), (*value)[k], file);
        continue;
      }
      const auto& table = parameter_table();
      const std::string& name = key;  // C++17 lambdas cannot capture a structured binding
      const auto info = std::find_if(table.begin(), table.end(), [&](const ParameterInfo& i) { return i.key == name; });
      if (info == table.end()) throw Error(ErrorKind::ParseError, file + ": unknown key '" + key + "'");
      if (info->type == ParameterType::Path && value->is_string())
        set_parameter(p, key, unrel(value->get<std::string>(), base).string(), file);
      else
        set_parameter(p, key, *value, file);
    }
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::ParseError) throw;
    throw Error(ErrorKind::ParseError, e.what());
  }
  return p;
}

PipelineParams read_project(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(ErrorKind::FileNotFound, path.string() + ": no such project file");
  // A FIFO or device would block or never end: only regular files.
  if (!fs::is_regular_file(st)) throw Error(ErrorKind::NotAFile, path.string() + ": not a regular file");
  std::ifstream in(path);
  if (!in) throw Error(ErrorKind::IoError, path.string() + ": cannot open");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e509
    throw Error(ErrorKind::ParseError, path.string() + ": " + e.what());
  }
  return project_from_json(j, fs::absolute(path).parent_path(), path.string());
}

namespace {
void write_text_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw Error(ErrorKind::IoError, tmp.string() + ": cannot write");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(ErrorKind::IoError, tmp.string() + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(ErrorKind::IoError, path.string() + ": cannot rename the temporary file into place");
  }
}
}  // namespace

void write_project(const fs::path& path, const PipelineParams& params) {
  const fs::path base = fs::absolute(path).parent_path();
  json j = project_to_json(params, base);
  j["version"] = 2;  // 2: the parameter table's keys (parameters.h)
  write_text_atomic(path, j.dump(2) + "\n");
}

json metrics_json(const PipelineParams& params, const PipelineResult& r) {
  json m;
  m["params"] = project_to_json(params, {});
  m["run"] = run_info_json(params.coord_options.threads);
  // The inputs' validation reports (topology: the aligned sources and T1 keep
  // the inputs' faces).
  json inputs = {{"s0", mesh_summary_json(params.s0.generic_string(), r.S0_aligned)},
                 {"s1", mesh_summary_json(params.s1.generic_string(), r.S1_aligned)},
                 {"targets", json::array()}};
  for (std::size_t k = 0; k < r.targets.size(); ++k)
    inputs["targets"].push_back(
        mesh_summary_json(k < params.t0.size() ? params.t0[k].generic_string() : std::string(), r.targets[k].T1));
  m["inputs"] = inputs;
  json sizes = {{"N_source", r.num_source_points}, {"Nc", r.cage.num_vertices()}, {"Fc", r.cage.num_faces()}};
  sizes["targets"] = json::array();
  for (const auto& t : r.targets) sizes["targets"].push_back({{"vertices", t.T1.num_vertices()}, {"faces", t.T1.num_faces()}});
  m["sizes"] = sizes;
  std::vector<double> T(16);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) T[4 * i + c] = r.alignment.transform(i, c);
  m["alignment"] = {{"mode_used", to_string(r.alignment.mode_used)},
                    {"transform", T},
                    {"scale", r.alignment.scale},
                    {"mismatch", r.alignment.mismatch},
                    {"ambiguous", r.alignment.ambiguous},
                    {"runner_up_mismatch", r.alignment.runner_up_mismatch},
                    {"description", r.alignment.description}};
  json outside = json::array();
  for (std::size_t k = 1; k < r.cage_report.outside.size(); ++k) outside.push_back(r.cage_report.outside[k]);
  m["cage"] = {{"kind", to_string(params.cage.kind)},
               {"vertices", r.cage_report.num_vertices},
               {"faces", r.cage_report.num_faces},
               {"scale", r.cage_report.scale},
               {"self_intersections", r.cage_report.self_intersecting_pairs},
               {"flipped_orientation", r.cage_report.flipped_orientation},
               {"outside_source", r.cage_report.outside.empty() ? 0 : r.cage_report.outside[0]},
               {"outside_targets", outside}};
  const FitResult& f = r.fit;
  m["fit"] = {{"mode", to_string(params.fit.mode)},
              {"regularizer", to_string(params.fit.regularizer)},
              {"weight", params.fit.weight},
              {"lambda2", f.lambda2},
              {"residual_rms", f.residual_rms},
              {"residual_relative", f.residual_relative},
              {"full_map_residual_relative", f.full_map_residual_relative},
              {"max_cage_displacement_relative", f.displacement_norm},
              {"rank", f.rank},
              {"rank_deficient", f.rank_deficient},
              {"rcond", f.rcond},
              {"iterations", f.iterations},
              {"energy", f.energy}};
  m["targets"] = json::array();
  for (std::size_t k = 0; k < r.targets.size(); ++k) {
    const TargetResult& t = r.targets[k];
    json tj = {{"input", k < params.t0.size() ? params.t0[k].generic_string() : std::string()},
               {"vertices", t.T1.num_vertices()},
               {"faces", t.T1.num_faces()},
               {"inverted_faces", t.check.inverted_faces},
               {"outside_points", t.check.outside_points},
               {"deformed_cage_self_intersections", t.check.deformed_cage_self_intersections}};
    if (t.local) {
      const LocalCages& lc = t.local_cages;
      json parts = json::array();
      for (const LocalPartReport& pr : lc.parts)
        parts.push_back({{"source_vertices", pr.source_vertices},
                         {"target_vertices", pr.target_vertices},
                         {"caged", pr.caged},
                         {"note", pr.note},
                         {"cage_vertices", pr.cage_vertices},
                         {"fit_vertices", pr.fit_vertices},
                         {"target_weighted", pr.target_weighted},
                         {"global_residual_relative", pr.global_residual_relative},
                         {"local_residual_relative", pr.local_residual_relative}});
      tj["local_cages"] = {{"applied", true},
                           {"parts", static_cast<int>(lc.parts.size())},
                           {"caged_parts", lc.caged_parts},
                           {"requested_parts", params.local_cages.parts},
                           {"blend", params.local_cages.blend},
                           {"margin", params.local_cages.margin},
                           {"anchor", params.local_cages.anchor},
                           {"blend_kind", params.local_cages.anchor > 0 ? "gradient" : "linear"},
                           {"seconds", lc.seconds},
                           {"decided_on_frame", r.local_cages_frame},
                           {"per_part", parts}};
    }
    if (t.error) tj["reference"] = reference_json(*t.error);
    if (t.error_refined) tj["reference_refined"] = reference_json(*t.error_refined);
    if (t.error_optimized) tj["reference_optimized"] = reference_json(*t.error_optimized);
    if (t.do_nothing_error) tj["do_nothing"] = reference_json(*t.do_nothing_error);
    if (t.refined) {
      const RefineResult& rf = t.refine;
      tj["refine"] = {{"weight", params.refinement.weight},
                      {"iterations", rf.iterations},         {"converged", rf.converged},
                      {"energy", rf.energy},                 {"inverted_faces_before", rf.inverted_before},
                      {"inverted_faces_after_arap", rf.inverted_after_arap},
                      {"inverted_faces_after", rf.inverted_after},
                      {"repaired_regions", rf.repaired_regions}, {"repair_note", rf.repair_note},
                      {"area_band", params.refinement.area_band},
                      {"area_repair_rings", params.refinement.area_max_rings},
                      {"outside_band_before", rf.outside_band_before},
                      {"outside_band_after", rf.outside_band_after},
                      {"area_repaired_regions", rf.area_repaired_regions},
                      {"seconds_factorize", rf.seconds_factorize}, {"seconds_solve", rf.seconds_solve},
                      {"seconds_repair", rf.seconds_repair}};
    }
    if (t.optimized) {
      const DetailResult& d = t.detail;
      tj["optimize"] = {{"omega", params.detail.omega},
                        {"iterations", d.iterations},
                        {"converged", d.converged},
                        {"energy", d.energy},
                        {"inverted_faces", t.T_op_inverted_faces},
                        {"reverted_vertices", d.reverted_vertices},
                        {"area_guarded_faces", d.guarded_faces},
                        {"detail_loss_mean_before", d.detail_loss_mean_before},
                        {"detail_loss_max_before", d.detail_loss_max_before},
                        {"detail_loss_mean_after", d.detail_loss_mean_after},
                        {"detail_loss_max_after", d.detail_loss_max_after},
                        {"seconds_factorize", d.seconds_factorize},
                        {"seconds_solve", d.seconds_solve}};
    }
    if (!t.frames.empty()) {
      const InterpolationResult& ir = t.interpolation;
      tj["interpolation"] = {{"method", to_string(params.interpolation.method)},
                             {"frames", params.interpolation.frames},
                             {"iterations", ir.iterations},
                             {"energy", ir.energy},
                             {"edge_length_deviation_max", ir.edge_length_deviation_max},
                             {"edge_length_deviation_mean", ir.edge_length_deviation_mean},
                             {"cg_iterations", ir.cg_iterations},
                             {"seconds_start", ir.seconds_start},
                             {"seconds_preconditioner", ir.seconds_preconditioner},
                             {"seconds_refine", ir.seconds_refine},
                             {"seconds", ir.seconds}};
    }
    m["targets"].push_back(tj);
  }
  // The first target's stages at the top level as well (the single-target
  // layout that scripts read).
  if (!m["targets"].empty()) {
    for (const char* key : {"refine", "optimize", "interpolation"})
      if (m["targets"][0].contains(key)) m[key] = m["targets"][0][key];
  }
  if (r.sequence.frames > 0) {
    const SequenceResult& sq = r.sequence;
    auto coherence = [](const TemporalCoherence& c) {
      return json{{"source_acceleration_rms", c.source_acceleration_rms},
                  {"output_acceleration_rms", c.output_acceleration_rms},
                  {"ratio", c.ratio},
                  {"max_frame_ratio", c.max_frame_ratio},
                  {"worst_frame", c.worst_frame}};
    };
    json sj = {{"frames", sq.frames},
               {"files", sq.files},
               {"seconds", sq.seconds},
               {"seconds_per_frame", sq.seconds_per_frame},
               {"frames_per_second", sq.seconds_per_frame > 0 ? 1.0 / sq.seconds_per_frame : 0.0},
               {"fit_residual_relative", sq.fit_residual_relative},
               {"fit_residual_relative_max",
                sq.fit_residual_relative.empty()
                    ? 0.0
                    : *std::max_element(sq.fit_residual_relative.begin(), sq.fit_residual_relative.end())},
               {"fit_iterations", sq.fit_iterations},
               {"inbetweens", params.sequence.inbetweens},
               {"output_frames", sq.targets.empty() ? 0
                                 : static_cast<int>(sq.targets[0].output_frames.empty()
                                                        ? sq.targets[0].frames.size()
                                                        : sq.targets[0].output_frames.size())},
               {"warnings", sq.warnings}};
    sj["targets"] = json::array();
    for (const SequenceTarget& t : sq.targets) {
      json tj = {{"inverted_faces", t.inverted_faces},
                 {"inverted_faces_max",
                  t.inverted_faces.empty() ? 0 : *std::max_element(t.inverted_faces.begin(), t.inverted_faces.end())},
                 {"inverted_faces_sum", std::accumulate(t.inverted_faces.begin(), t.inverted_faces.end(), 0,
                                                        [](int a, int b) { return a + std::max(b, 0); })},
                 {"temporal_coherence", coherence(t.coherence)}};
      if (!t.reference_error.empty()) {
        json rms = json::array(), off = json::array(), mx = json::array();
        double sum = 0.0, sum_off = 0.0;
        for (const ReferenceError& e : t.reference_error) {
          rms.push_back(e.rms), off.push_back(e.rms_offset_removed), mx.push_back(e.max);
          sum += e.rms, sum_off += e.rms_offset_removed;
        }
        const double n = static_cast<double>(t.reference_error.size());
        tj["reference"] = {{"rms", rms},
                           {"rms_offset_removed", off},
                           {"max", mx},
                           {"rms_mean", sum / n},
                           {"rms_offset_removed_mean", sum_off / n}};
      }
      auto sum_max = [](const std::vector<int>& v) {
        int sum = 0, mx = 0;
        for (int x : v) sum += std::max(x, 0), mx = std::max(mx, x);
        return std::make_pair(sum, mx);
      };
      if (!t.refine_iterations.empty()) {
        tj["transfer_inverted_faces"] = t.transfer_inverted_faces;
        tj["refined_inverted_faces"] = t.refined_inverted_faces;
        tj["refined_inverted_faces_sum"] = sum_max(t.refined_inverted_faces).first;
        tj["refined_inverted_faces_max"] = sum_max(t.refined_inverted_faces).second;
        tj["refine_iterations"] = t.refine_iterations;
        tj["refine_warm_started"] = t.refine_warm_started;
        tj["refine_seconds"] = t.refine_seconds;
        tj["temporal_coherence_transfer"] = coherence(t.coherence_transfer);
      }
      if (!t.detail_iterations.empty()) {
        tj["detail_iterations"] = t.detail_iterations;
        tj["temporal_coherence_transfer"] = coherence(t.coherence_transfer);
        if (!t.refine_iterations.empty()) tj["temporal_coherence_refined"] = coherence(t.coherence_refined);
      }
      sj["targets"].push_back(tj);
    }
    // The first target's figure at the top of the object, as for the stages.
    if (!sq.targets.empty()) sj["temporal_coherence"] = coherence(sq.targets[0].coherence);
    m["sequence"] = sj;
  }
  json st = json::object();
  double total = 0.0;
  for (const auto& [name, s] : r.stage_seconds) {
    st[name] = s;
    total += s;
  }
  m["stage_seconds"] = st;
  m["total_seconds"] = total;
  m["warnings"] = r.warnings();
  return m;
}

std::vector<std::string> output_file_names(const PipelineParams& p, const PipelineResult& r) {
  std::vector<std::string> names;
  const bool several = r.targets.size() > 1;
  for (std::size_t k = 0; k < r.targets.size(); ++k) {
    const TargetResult& t = r.targets[k];
    const std::string tag = several ? "_" + std::to_string(k) : std::string();
    const std::string ext = output_extension(k < p.t0.size() ? p.t0[k] : fs::path("x.obj"), t.T1);
    names.push_back("T1" + tag + ext);
    if (t.refined) names.push_back("T_ref" + tag + ext);
    if (t.optimized) names.push_back("T_op" + tag + ext);
    for (std::size_t f = 0; f < t.frames.size(); ++f) names.push_back(frame_file_name(f, t.frames.size(), tag) + ext);
  }
  // A sequence: the rest targets (the animation's base, for cagex export)
  // and every target's frames.
  for (std::size_t k = 0; k < r.sequence.targets.size(); ++k) {
    const std::string tag = several ? "_" + std::to_string(k) : std::string();
    const std::string ext = output_extension(k < p.t0.size() ? p.t0[k] : fs::path("x.obj"), r.targets[k].T1);
    names.push_back("T0" + tag + ext);
    const SequenceTarget& st = r.sequence.targets[k];
    const std::size_t n = st.output_frames.empty() ? st.frames.size() : st.output_frames.size();
    for (std::size_t f = 0; f < n; ++f) names.push_back(sequence_file_name(f, n, tag) + ext);
  }
  names.push_back("cage.obj");
  names.push_back("cage_deformed.obj");
  names.push_back("S0_aligned" + output_extension(p.s0, r.S0_aligned));
  names.push_back("S1_aligned" + output_extension(p.s1, r.S1_aligned));
  return names;
}

namespace {
// Zero-padded to at least 3 digits, more when count needs them, so that
// names sort in frame order.
std::string padded(std::size_t index, std::size_t count) {
  std::size_t width = 3;
  for (std::size_t n = 1000; n < count; n *= 10) ++width;
  std::string digits = std::to_string(index);
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return digits;
}
}  // namespace

std::string frame_file_name(std::size_t index, std::size_t count, const std::string& tag) {
  return "frame" + tag + "_" + padded(index, count);
}

std::string sequence_file_name(std::size_t index, std::size_t count, const std::string& tag) {
  return "sequence" + tag + "_" + padded(index, count);
}

PipelineInputs read_pipeline_inputs(const PipelineParams& p) {
  if (p.s0.empty() || p.s1.empty() || p.t0.empty())
    throw Error(ErrorKind::InvalidArgument, "run: --s0, --s1 and at least one --t0 are required");
  if (!p.reference.empty() && p.reference.size() != p.t0.size())
    throw Error(ErrorKind::InvalidArgument, "run: " + std::to_string(p.reference.size()) + " --reference files for " +
                                                std::to_string(p.t0.size()) + " --t0 files (give one per target)");
  PipelineInputs in;
  in.s0 = read_mesh(p.s0);
  in.s1 = read_mesh(p.s1);
  for (std::size_t f = 0; f < p.s1_frames.size(); ++f) {
    // Frame 0 is s1 (the same file, read once).
    if (f == 0 && p.s1_frames[0] == p.s1) {
      in.s1_frames.push_back(in.s1.V);
      continue;
    }
    const SurfaceMesh frame = read_mesh(p.s1_frames[f]);
    if (frame.num_vertices() != in.s0.num_vertices() || !frame.same_faces(in.s0))
      throw Error(ErrorKind::Mismatch, p.s1_frames[f].string() + " (frame " + std::to_string(f) + " of S1): has " +
                                           std::to_string(frame.num_vertices()) + " vertices and " +
                                           std::to_string(frame.num_faces()) + " faces but S0 " + p.s0.string() +
                                           " has " + std::to_string(in.s0.num_vertices()) + " and " +
                                           std::to_string(in.s0.num_faces()) + ": the poses must be isomorphic");
    in.s1_frames.push_back(frame.V);
  }
  if (in.s1.num_vertices() != in.s0.num_vertices())
    throw Error(ErrorKind::Mismatch, p.s1.string() + ": has " + std::to_string(in.s1.num_vertices()) +
                                         " vertices but S0 " + p.s0.string() + " has " +
                                         std::to_string(in.s0.num_vertices()) + ": the poses must be isomorphic");
  if (!in.s1.same_faces(in.s0))
    throw Error(ErrorKind::Mismatch, p.s1.string() + ": its faces differ from those of S0 " + p.s0.string() +
                                         ": the poses must be isomorphic");
  for (const auto& t : p.t0) in.t0.push_back(read_mesh(t));
  if (!p.sequence_reference.empty()) {
    const std::size_t frames = p.s1_frames.size();
    if (frames < 2)
      throw Error(ErrorKind::InvalidArgument,
                  "run: --sequence-reference needs a source sequence (--s1 with several frames); for the single "
                  "pose use --reference");
    if (p.t0.size() != 1)
      throw Error(ErrorKind::InvalidArgument, "run: --sequence-reference needs exactly one --t0 (got " +
                                                  std::to_string(p.t0.size()) + ")");
    if (p.sequence_reference.size() != frames)
      throw Error(ErrorKind::InvalidArgument,
                  "run: " + std::to_string(p.sequence_reference.size()) + " --sequence-reference files for " +
                      std::to_string(frames) + " frames of --s1 (give one per frame, in the same order)");
    for (const auto& r : p.sequence_reference) {
      const SurfaceMesh ref = read_mesh(r);
      if (ref.num_vertices() != in.t0[0].num_vertices())
        throw Error(ErrorKind::Mismatch, r.string() + ": has " + std::to_string(ref.num_vertices()) +
                                             " vertices but the target " + p.t0[0].string() + " has " +
                                             std::to_string(in.t0[0].num_vertices()));
      in.sequence_references.push_back(ref.V);
    }
  }
  for (std::size_t k = 0; k < p.reference.size(); ++k) {
    in.references.push_back(read_mesh(p.reference[k]));
    if (in.references.back().num_vertices() != in.t0[k].num_vertices())
      throw Error(ErrorKind::Mismatch, p.reference[k].string() + ": has " +
                                           std::to_string(in.references.back().num_vertices()) +
                                           " vertices but its target " + p.t0[k].string() + " has " +
                                           std::to_string(in.t0[k].num_vertices()));
  }
  return in;
}

namespace {

bool process_alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

// ".NAME.tmp-PID" and ".NAME.old-PID" beside the output folder, left by a
// run that was killed: removed when their process is gone.
void remove_stale_temporaries(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (const char* kind : {".tmp-", ".old-"}) {
    const std::string prefix = "." + name + kind;
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string n = it->path().filename().string();
      if (n.rfind(prefix, 0) != 0) continue;
      const std::string digits = n.substr(prefix.size());
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      if (!process_alive(std::stol(digits))) fs::remove_all(it->path(), ec);
    }
  }
}

}  // namespace

void check_output_folder(const fs::path& out) {
  if (out.empty()) throw Error(ErrorKind::InvalidArgument, "run: no output folder (--out) given");
  std::error_code ec;
  const fs::file_status st = fs::status(out, ec);
  if (!fs::exists(st)) {
    const fs::path parent = fs::absolute(out).parent_path();
    if (fs::exists(parent) && !fs::is_directory(parent))
      throw Error(ErrorKind::InvalidArgument, out.string() + ": its parent " + parent.string() + " is not a folder");
    return;
  }
  if (!fs::is_directory(st)) throw Error(ErrorKind::InvalidArgument, out.string() + ": exists and is not a folder");
  // A re-run replaces the folder as a whole, so it must be a run's folder
  // (or empty): never someone's folder of other files.
  if (fs::exists(out / "metrics.json") || fs::is_empty(out, ec)) return;
  throw Error(ErrorKind::InvalidArgument, out.string() +
                                              ": exists and is not an output folder of cagex run (no metrics.json); "
                                              "give a new or empty folder");
}

std::vector<std::string> write_pipeline_outputs(const PipelineParams& p, const PipelineResult& r,
                                                const nlohmann::json& extra) {
  check_output_folder(p.out);
  std::error_code ec;
  const fs::path out = fs::absolute(p.out).lexically_normal();
  const fs::path target = out.filename().empty() ? out.parent_path() : out;
  const fs::path parent = target.parent_path();
  const std::string name = target.filename().string();
  fs::create_directories(parent, ec);
  remove_stale_temporaries(parent, name);
  const std::string pid = std::to_string(::getpid());
  const fs::path tmp = parent / ("." + name + ".tmp-" + pid), old = parent / ("." + name + ".old-" + pid);
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec) || ec)
    throw Error(ErrorKind::IoError, tmp.string() + ": cannot create the temporary output folder");
  std::vector<std::string> names = output_file_names(p, r);
  try {
    std::size_t i = 0;
    auto put = [&](const SurfaceMesh& mesh) { write_mesh(tmp / names.at(i++), mesh); };
    for (const TargetResult& t : r.targets) {
      put(t.T1);
      if (t.refined) put(t.T_ref);
      if (t.optimized) put(t.T_op);
      SurfaceMesh frame = t.T1;
      for (const Eigen::MatrixX3d& X : t.frames) {
        frame.V = X;
        put(frame);
      }
    }
    for (std::size_t k = 0; k < r.sequence.targets.size(); ++k) {
      const SequenceTarget& st = r.sequence.targets[k];
      SurfaceMesh frame = r.targets[k].T1;
      frame.V = st.rest;
      put(frame);
      for (const Eigen::MatrixX3d& X : st.output_frames.empty() ? st.frames : st.output_frames) {
        frame.V = X;
        put(frame);
      }
    }
    put(SurfaceMesh::from_triangles(r.cage.V, r.cage.F));
    put(SurfaceMesh::from_triangles(r.deformed_cage_V, r.cage.F));
    put(r.S0_aligned);
    put(r.S1_aligned);
    json m = metrics_json(p, r);
    if (extra.is_object()) m.update(extra);
    m["outputs"] = names;
    std::ofstream mo(tmp / "metrics.json");
    mo << m.dump(2) << "\n";
    mo.flush();
    if (!mo) throw Error(ErrorKind::IoError, (tmp / "metrics.json").string() + ": write failed");
    mo.close();
    names.push_back("metrics.json");
    // Everything exists: the new folder replaces the old one as a whole (no
    // file of an earlier run stays beside the new ones), by two renames.
    if (fs::exists(target)) {
      fs::rename(target, old, ec);
      if (ec) throw Error(ErrorKind::IoError, target.string() + ": cannot move the previous run aside: " + ec.message());
    }
    fs::rename(tmp, target, ec);
    if (ec) {
      std::error_code ec2;
      if (fs::exists(old)) fs::rename(old, target, ec2);
      throw Error(ErrorKind::IoError, target.string() + ": cannot move the outputs into place: " + ec.message());
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(old, ec);
  return names;
}

}  // namespace cagex
