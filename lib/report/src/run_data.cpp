// Reading a run folder for the report, and the measures' statistics.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/project.h"
#include "cagex/shape/detail_optimization.h"
#include "report_model.h"

namespace fs = std::filesystem;

namespace cagex::reporting {

const std::vector<std::string> kMapOrder = {
    "mean_curvature",       "gaussian_curvature", "area_log2_ratio",
    "conformal_distortion", "edge_length_change", "inverted",
    "detail_loss",          "reference_error",    "branch_difference"};

namespace {

std::optional<fs::path> find_mesh(const fs::path& dir, const std::string& stem) {
  for (const char* ext : {".obj", ".off", ".ply", ".stl", ".vtp", ".om"}) {
    const fs::path p = dir / (stem + ext);
    if (fs::is_regular_file(p)) return p;
  }
  return std::nullopt;
}

// A path of metrics.json: as written, else relative to the run folder's
// parent, else to the run folder.
std::optional<fs::path> resolve(const fs::path& run_dir, const std::string& text) {
  if (text.empty()) return std::nullopt;
  const fs::path p = text;
  for (const fs::path& c : {p, fs::absolute(run_dir).parent_path() / p, run_dir / p})
    if (fs::is_regular_file(c)) return c;
  return std::nullopt;
}

std::string first_path(const nlohmann::json& params, const char* key) {
  if (!params.contains(key)) return {};
  nlohmann::json v = params[key];
  if (v.is_array()) {
    if (v.empty()) return {};
    v = v.front();
  }
  return v.is_string() ? v.get<std::string>() : std::string();
}

}  // namespace

RunData load_run(const fs::path& dir) {
  RunData run;
  run.dir = dir;
  run.label = fs::absolute(dir).lexically_normal().filename().string();
  if (run.label.empty())
    run.label = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  const fs::path metrics = dir / "metrics.json";
  if (!fs::is_directory(dir))
    throw Error(ErrorKind::InvalidArgument,
                dir.string() + ": is not a folder (give a `cagex run --out` folder)");
  if (!fs::is_regular_file(metrics))
    throw Error(ErrorKind::InvalidArgument,
                dir.string() + ": has no metrics.json: not an output folder of cagex run");
  {
    std::ifstream in(metrics);
    run.metrics = nlohmann::json::parse(in, nullptr, false);
  }
  if (run.metrics.is_discarded() || !run.metrics.is_object())
    throw Error(ErrorKind::ParseError, metrics.string() + ": is not a JSON object");
  for (const char* key : {"params", "stage_seconds", "cage", "fit", "targets", "warnings"})
    if (!run.metrics.contains(key))
      throw Error(ErrorKind::ParseError,
                  metrics.string() + ": has no '" + key + "' (not written by cagex run?)");
  // The parameters, checked by the parameter table as a project file is
  // (paths stay as written: base "" keeps them).
  run.params = project_from_json(run.metrics["params"], {}, metrics.string());

  // The first target's result (a run of several targets names them _0, _1, ...).
  const bool several = run.metrics["targets"].size() > 1;
  const std::string tag = several ? "_0" : "";
  if (auto p = find_mesh(dir, "T_op" + tag)) {
    run.result = read_mesh(*p);
    run.result_name = "T_op";
  } else if (auto q = find_mesh(dir, "T1" + tag)) {
    run.result = read_mesh(*q);
    run.result_name = "T1";
  } else {
    run.notes.push_back(run.label + ": no T1 or T_op mesh in the folder: no colour maps");
  }
  const std::string t0_text = first_path(run.metrics["params"], "t0");
  if (auto p = resolve(dir, t0_text))
    run.t0 = read_mesh(*p);
  else
    run.notes.push_back(
        run.label + ": T0 '" + t0_text +
        "' not found: no T0 picture and no maps against T0 (distortion, detail loss)");
  const std::string ref_text = first_path(run.metrics["params"], "reference");
  if (!ref_text.empty()) {
    if (auto p = resolve(dir, ref_text))
      run.reference = read_mesh(*p);
    else
      run.notes.push_back(run.label + ": reference '" + ref_text + "' not found: no error map");
  }

  if (run.result) {
    const SurfaceMesh& X = *run.result;
    std::vector<QualityMap> maps = curvature_maps(X);
    if (run.t0 && run.t0->num_vertices() == X.num_vertices() && run.t0->same_faces(X)) {
      for (QualityMap& m : distortion_maps(*run.t0, X)) maps.push_back(std::move(m));
      maps.push_back(
          magnitude_map("detail_loss", "Detail loss | |Lx| - |L x0| |", detail_loss(*run.t0, X.V)));
    } else if (run.t0) {
      run.notes.push_back(run.label + ": T0 does not have " + run.result_name +
                          "'s faces: no maps against T0");
    }
    if (run.reference && run.reference->num_vertices() == X.num_vertices())
      maps.push_back(reference_error_map(X.V, run.reference->V));
    for (const std::string& name : kMapOrder)
      for (QualityMap& m : maps)
        if (m.name == name) run.maps.push_back({m, statistics(m.values)});
  }
  return run;
}

}  // namespace cagex::reporting
