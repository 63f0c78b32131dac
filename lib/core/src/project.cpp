// Project files, metrics.json and the atomic output folder of `cagex run`.
#include "cagex/project.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "cagex/error.h"
#include "cagex/mesh_io.h"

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

void reject_unknown(const json& j, const std::set<std::string>& keys, const std::string& where,
                    const std::string& file) {
  if (!j.is_object()) throw Error(ErrorKind::ParseError, file + ": " + where + " must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key()))
      throw Error(ErrorKind::ParseError, file + ": unknown key '" + where + (where.empty() ? "" : ".") + it.key() + "'");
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

SurfaceMesh cage_mesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) { return SurfaceMesh::from_triangles(V, F); }

json reference_json(const ReferenceError& e) {
  return {{"rms", e.rms}, {"max", e.max}, {"rms_offset_removed", e.rms_offset_removed}};
}

}  // namespace

json project_to_json(const PipelineParams& p, const fs::path& base) {
  json j;
  j["s0"] = rel(p.s0, base);
  j["s1"] = rel(p.s1, base);
  j["t0"] = json::array();
  for (const auto& t : p.t0) j["t0"].push_back(rel(t, base));
  j["reference"] = json::array();
  for (const auto& r : p.reference) j["reference"].push_back(rel(r, base));
  j["out"] = rel(p.out, base);
  std::vector<double> m(16);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[4 * r + c] = p.align.matrix(r, c);
  j["align"] = {{"mode", to_string(p.align.mode)},
                {"flips", {p.align.flips[0], p.align.flips[1], p.align.flips[2]}},
                {"matrix", m},
                {"scale_to_target", p.align.scale_to_target}};
  j["cage"] = {{"kind", to_string(p.cage.kind)},
               {"vertices", p.cage.vertex_budget},
               {"margin", p.cage.margin},
               {"file", rel(p.cage.file, base)}};
  j["coords"] = to_string(p.coords);
  j["harmonic_resolution"] = p.coord_options.harmonic_resolution;
  j["threads"] = p.coord_options.threads;
  j["fit"] = {{"mode", to_string(p.fit.mode)},
              {"regularizer", to_string(p.fit.regularizer)},
              {"weight", p.fit.weight},
              {"max_iterations", p.fit.max_iterations},
              {"tolerance", p.fit.tolerance}};
  j["optimize"] = p.optimize;
  j["omega"] = p.omega;
  j["frames"] = p.frames;
  j["interp"] = p.interp;
  return j;
}

PipelineParams project_from_json(const json& j, const fs::path& base, const std::string& file) {
  reject_unknown(j,
                 {"s0", "s1", "t0", "reference", "out", "align", "cage", "coords", "harmonic_resolution", "threads",
                  "fit", "optimize", "omega", "frames", "interp", "view", "version"},
                 "", file);
  PipelineParams p;
  std::string s;
  if (j.contains("s0")) { get_if(j, "s0", s, file); p.s0 = unrel(s, base); }
  if (j.contains("s1")) { get_if(j, "s1", s, file); p.s1 = unrel(s, base); }
  if (j.contains("out")) { get_if(j, "out", s, file); p.out = unrel(s, base); }
  auto path_list = [&](const char* key, std::vector<fs::path>& out) {
    if (!j.contains(key)) return;
    std::vector<std::string> v;
    if (j.at(key).is_string()) v.push_back(j.at(key).get<std::string>());
    else get_if(j, key, v, file);
    for (const auto& x : v) out.push_back(unrel(x, base));
  };
  path_list("t0", p.t0);
  path_list("reference", p.reference);
  if (j.contains("align")) {
    const json& a = j.at("align");
    reject_unknown(a, {"mode", "flips", "matrix", "scale_to_target"}, "align", file);
    if (a.contains("mode")) { get_if(a, "mode", s, file); p.align.mode = align_mode_from_string(s); }
    if (a.contains("flips")) {
      std::vector<bool> f;
      get_if(a, "flips", f, file);
      if (f.size() != 3) throw Error(ErrorKind::ParseError, file + ": align.flips must have 3 entries");
      for (int k = 0; k < 3; ++k) p.align.flips[k] = f[k];
    }
    if (a.contains("matrix")) {
      std::vector<double> m;
      get_if(a, "matrix", m, file);
      if (m.size() != 16 && m.size() != 12)
        throw Error(ErrorKind::ParseError, file + ": align.matrix must have 12 or 16 numbers (row-major)");
      for (std::size_t i = 0; i < m.size(); ++i) p.align.matrix(static_cast<int>(i / 4), static_cast<int>(i % 4)) = m[i];
    }
    get_if(a, "scale_to_target", p.align.scale_to_target, file);
  }
  if (j.contains("cage")) {
    const json& c = j.at("cage");
    reject_unknown(c, {"kind", "vertices", "margin", "file"}, "cage", file);
    if (c.contains("kind")) { get_if(c, "kind", s, file); p.cage.kind = cage_kind_from_string(s); }
    get_if(c, "vertices", p.cage.vertex_budget, file);
    get_if(c, "margin", p.cage.margin, file);
    if (c.contains("file")) { get_if(c, "file", s, file); p.cage.file = unrel(s, base); }
  }
  if (j.contains("coords")) { get_if(j, "coords", s, file); p.coords = coordinate_kind_from_string(s); }
  get_if(j, "harmonic_resolution", p.coord_options.harmonic_resolution, file);
  get_if(j, "threads", p.coord_options.threads, file);
  if (j.contains("fit")) {
    const json& f = j.at("fit");
    reject_unknown(f, {"mode", "regularizer", "weight", "max_iterations", "tolerance"}, "fit", file);
    if (f.contains("mode")) { get_if(f, "mode", s, file); p.fit.mode = fit_mode_from_string(s); }
    if (f.contains("regularizer")) { get_if(f, "regularizer", s, file); p.fit.regularizer = regularizer_from_string(s); }
    get_if(f, "weight", p.fit.weight, file);
    get_if(f, "max_iterations", p.fit.max_iterations, file);
    get_if(f, "tolerance", p.fit.tolerance, file);
  }
  get_if(j, "optimize", p.optimize, file);
  get_if(j, "omega", p.omega, file);
  get_if(j, "frames", p.frames, file);
  get_if(j, "interp", p.interp, file);
  return p;
}

PipelineParams read_project(const fs::path& path) {
  std::ifstream in(path);
  if (!fs::exists(path)) throw Error(ErrorKind::FileNotFound, path.string() + ": no such project file");
  if (!in) throw Error(ErrorKind::IoError, path.string() + ": cannot open");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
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
  j["version"] = 1;
  write_text_atomic(path, j.dump(2) + "\n");
}

json metrics_json(const PipelineParams& params, const PipelineResult& r) {
  json m;
  m["params"] = project_to_json(params, {});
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
    if (t.error) tj["reference"] = reference_json(*t.error);
    if (t.do_nothing_error) tj["do_nothing"] = reference_json(*t.do_nothing_error);
    m["targets"].push_back(tj);
  }
  json st = json::object();
  double total = 0.0;
  for (const auto& [name, s] : r.stage_seconds) {
    st[name] = s;
    total += s;
  }
  m["stage_seconds"] = st;
  m["total_seconds"] = total;
  m["warnings"] = r.warnings;
  return m;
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
  if (in.s1.num_vertices() != in.s0.num_vertices())
    throw Error(ErrorKind::Mismatch, p.s1.string() + ": has " + std::to_string(in.s1.num_vertices()) +
                                         " vertices but S0 " + p.s0.string() + " has " +
                                         std::to_string(in.s0.num_vertices()) + ": the poses must be isomorphic");
  if (!in.s1.same_faces(in.s0))
    throw Error(ErrorKind::Mismatch, p.s1.string() + ": its faces differ from those of S0 " + p.s0.string() +
                                         ": the poses must be isomorphic");
  for (const auto& t : p.t0) in.t0.push_back(read_mesh(t));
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

std::vector<std::string> write_pipeline_outputs(const PipelineParams& p, const PipelineResult& r,
                                                const std::vector<std::pair<std::string, SurfaceMesh>>& extra_meshes,
                                                const json& extra) {
  if (p.out.empty()) throw Error(ErrorKind::InvalidArgument, "run: no output folder (--out) given");
  std::error_code ec;
  if (fs::exists(p.out) && !fs::is_directory(p.out))
    throw Error(ErrorKind::IoError, p.out.string() + ": exists and is not a folder");
  const fs::path parent = fs::absolute(p.out).parent_path();
  fs::create_directories(parent, ec);
  const fs::path tmp = parent / ("." + fs::absolute(p.out).filename().string() + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec) || ec)
    throw Error(ErrorKind::IoError, tmp.string() + ": cannot create the temporary output folder");
  std::vector<std::string> names;
  try {
    auto put = [&](const std::string& name, const SurfaceMesh& mesh) {
      write_mesh(tmp / name, mesh);
      names.push_back(name);
    };
    for (std::size_t k = 0; k < r.targets.size(); ++k) {
      const std::string stem = r.targets.size() > 1 ? "T1_" + std::to_string(k) : "T1";
      put(stem + output_extension(k < p.t0.size() ? p.t0[k] : fs::path("x.obj"), r.targets[k].T1), r.targets[k].T1);
    }
    put("cage.obj", cage_mesh(r.cage.V, r.cage.F));
    put("cage_deformed.obj", cage_mesh(r.deformed_cage_V, r.cage.F));
    put("S0_aligned" + output_extension(p.s0, r.S0_aligned), r.S0_aligned);
    put("S1_aligned" + output_extension(p.s1, r.S1_aligned), r.S1_aligned);
    for (const auto& [name, mesh] : extra_meshes) put(name, mesh);
    json m = metrics_json(p, r);
    if (extra.is_object()) m.update(extra);
    m["outputs"] = names;
    std::ofstream out(tmp / "metrics.json");
    out << m.dump(2) << "\n";
    out.flush();
    if (!out) throw Error(ErrorKind::IoError, (tmp / "metrics.json").string() + ": write failed");
    out.close();
    names.push_back("metrics.json");
    // Everything exists: move it in. Renames within one file system are atomic.
    fs::create_directories(p.out, ec);
    if (ec) throw Error(ErrorKind::IoError, p.out.string() + ": cannot create the output folder: " + ec.message());
    for (const auto& n : names) {
      fs::rename(tmp / n, p.out / n, ec);
      if (ec) throw Error(ErrorKind::IoError, (p.out / n).string() + ": cannot move into place: " + ec.message());
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(tmp, ec);
  return names;
}

}  // namespace cagex
