#include "cagex/vtk/screenshots.h"

#include <vtkPolyData.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cagex/shape/detail_optimization.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/quality/quality.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/render.h"

namespace fs = std::filesystem;

namespace cagex::vtk {
namespace {

const std::array<double, 3> kRestCage{0.15, 0.35, 0.85};
const std::array<double, 3> kDeformedCage{0.85, 0.25, 0.15};

// The first file in dir whose name is stem + a mesh extension.
std::optional<fs::path> find_mesh(const fs::path& dir, const std::string& stem) {
  for (const char* ext : {".obj", ".off", ".ply", ".stl", ".vtp"}) {
    const fs::path p = dir / (stem + ext);
    if (fs::is_regular_file(p)) return p;
  }
  return std::nullopt;
}

RenderItem surface(const SurfaceMesh& m, const ScreenshotOptions& o) {
  RenderItem it{to_polydata(m)};
  it.edges = o.edges;
  return it;
}

RenderItem cage_item(const SurfaceMesh& m, const std::array<double, 3>& colour) {
  RenderItem it{to_polydata(m)};
  it.wireframe = true;
  it.color = colour;
  return it;
}

RenderOptions render_options(const ScreenshotOptions& o, const std::string& title) {
  RenderOptions r;
  r.width = o.width;
  r.height = o.height;
  r.title = title;
  r.view = o.view;
  r.font_scale = o.font_scale;
  r.zoom = o.zoom;
  r.shift_up = o.shift_up;
  return r;
}

// One PNG per map of `maps` on mesh; names are prefix + map name.
void write_maps(const SurfaceMesh& mesh, const std::vector<QualityMap>& maps, const std::string& label,
                const fs::path& out_dir, const std::string& prefix, const ScreenshotOptions& o,
                std::vector<fs::path>* written) {
  auto pd = to_polydata(mesh);
  for (const QualityMap& m : maps) attach_map(pd, m);
  for (const QualityMap& m : maps) {
    RenderItem it{pd, m.name};
    it.edges = o.edges;
    const fs::path path = out_dir / (prefix + m.name + ".png");
    render_to_png({{{it}, ""}}, render_options(o, label + ": " + m.title), path);
    written->push_back(path);
  }
}

std::vector<QualityMap> maps_against(const SurfaceMesh& rest, const SurfaceMesh& deformed,
                                     const std::optional<SurfaceMesh>& reference) {
  std::vector<QualityMap> maps;
  if (rest.num_vertices() == deformed.num_vertices() && rest.same_faces(deformed)) {
    maps = distortion_maps(rest, deformed);
    maps.push_back(magnitude_map("detail_loss", "Detail loss | |Lx| - |L x0| |",
                                 detail_loss(rest, deformed.V)));
  }
  if (reference && reference->num_vertices() == deformed.num_vertices())
    maps.push_back(reference_error_map(deformed.V, reference->V));
  return maps;
}

// A path from metrics.json "params" (relative paths: to the working folder,
// else to the run folder's parent, else to the run folder).
std::optional<fs::path> metrics_path(const fs::path& run_dir, const char* key, std::size_t index = 0) {
  std::ifstream in(run_dir / "metrics.json");
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("params") || !j["params"].contains(key)) return std::nullopt;
  nlohmann::json v = j["params"][key];
  if (v.is_array()) {
    if (v.size() <= index) return std::nullopt;
    v = v[index];
  } else if (index > 0) {
    return std::nullopt;
  }
  if (!v.is_string()) return std::nullopt;
  const fs::path p = v.get<std::string>();
  for (const fs::path& c : {p, fs::absolute(run_dir).parent_path() / p, run_dir / p})
    if (fs::is_regular_file(c)) return c;
  return std::nullopt;
}

}  // namespace

std::vector<fs::path> write_run_screenshots(const fs::path& run_dir, const ScreenshotOptions& o) {
  const fs::path out = o.output_dir.empty() ? run_dir / "screenshots" : o.output_dir;
  auto load = [&](const std::string& stem) -> std::optional<SurfaceMesh> {
    if (auto p = find_mesh(run_dir, stem)) return read_mesh(*p);
    return std::nullopt;
  };
  const auto s0 = load("S0_aligned"), s1 = load("S1_aligned");
  const auto cage = load("cage"), cage1 = load("cage_deformed");
  // One target: T1, T_op, frame_000...; several: T1_0, T_op_0, frame_0_000,
  // T1_1, ... Every target is drawn; target 0's pictures keep the plain
  // names (sources.png, transfer.png, ...), target k's end in _k.
  const bool several = !find_mesh(run_dir, "T1") && find_mesh(run_dir, "T1_0");
  std::size_t targets = 1;
  if (several)
    while (find_mesh(run_dir, "T1_" + std::to_string(targets))) ++targets;

  std::vector<fs::path> written;
  auto put = [&](const std::vector<RenderPanel>& panels, const std::string& title, const std::string& name) {
    const fs::path path = out / name;
    render_to_png(panels, render_options(o, title), path);
    written.push_back(path);
  };
  if (s0 && s1) {
    RenderPanel a{{surface(*s0, o)}, "S0 (aligned)"}, b{{surface(*s1, o)}, "S1 (aligned)"};
    if (cage) a.items.push_back(cage_item(*cage, kRestCage));
    if (cage1) b.items.push_back(cage_item(*cage1, kDeformedCage));
    put({a, b}, "Sources", "sources.png");
  }
  bool any_target_output = false;
  for (std::size_t k = 0; k < targets; ++k) {
    const std::string tag = several ? "_" + std::to_string(k) : "";
    const std::string suffix = k == 0 ? "" : "_" + std::to_string(k);
    const std::string who = several ? " (target " + std::to_string(k) + ")" : "";
    const auto t1 = load("T1" + tag), top = load("T_op" + tag), tref = load("T_ref" + tag);
    std::optional<SurfaceMesh> t0, reference;
    if (k == 0 && !o.rest.empty()) t0 = read_mesh(o.rest);
    else if (auto p = metrics_path(run_dir, "t0", k)) t0 = read_mesh(*p);
    if (k == 0 && !o.reference.empty()) reference = read_mesh(o.reference);
    else if (auto p = metrics_path(run_dir, "reference", k)) reference = read_mesh(*p);

    std::vector<fs::path> frame_files;
    const std::string frame_prefix = several ? "frame_" + std::to_string(k) + "_" : "frame_";
    if (fs::is_directory(run_dir))
      for (const auto& e : fs::directory_iterator(run_dir))
        if (e.is_regular_file() && e.path().filename().string().rfind(frame_prefix, 0) == 0)
          frame_files.push_back(e.path());
    std::sort(frame_files.begin(), frame_files.end());
    any_target_output = any_target_output || t1 || top || !frame_files.empty();

    if (t0 && cage)
      put({{{surface(*t0, o), cage_item(*cage, kRestCage)}, "T0 with the cage"}}, "Target" + who,
          "target_cage" + suffix + ".png");
    if (t1) {
      RenderPanel b{{surface(*t1, o)}, "T1"};
      if (cage1) b.items.push_back(cage_item(*cage1, kDeformedCage));
      if (t0) put({{{surface(*t0, o)}, "T0"}, b}, "Transfer" + who, "transfer" + suffix + ".png");
      else put({b}, "Transfer" + who, "transfer" + suffix + ".png");
    }
    if (t1 && tref)
      put({{{surface(*t1, o)}, "T1"}, {{surface(*tref, o)}, "T_ref"}}, "Refinement" + who,
          "refined" + suffix + ".png");
    if (t1 && top)
      put({{{surface(*t1, o)}, "T1"}, {{surface(*top, o)}, "T_op"}}, "Detail optimisation" + who,
          "optimized" + suffix + ".png");
    if (!frame_files.empty()) {
      const int n = static_cast<int>(frame_files.size());
      const int m = std::min(n, std::max(2, o.max_frames));
      std::vector<RenderPanel> strip;
      for (int i = 0; i < m; ++i) {
        const int f = m == 1 ? 0 : static_cast<int>(std::lround(double(i) * (n - 1) / (m - 1)));
        strip.push_back({{surface(read_mesh(frame_files[f]), o)}, frame_files[f].stem().string()});
      }
      ScreenshotOptions narrow = o;
      narrow.width = o.width / 2;
      const fs::path path = out / ("frames" + suffix + ".png");
      render_to_png(strip, render_options(narrow, "Interpolation" + who), path);
      written.push_back(path);
    }
    const std::optional<SurfaceMesh>& final_mesh = top ? top : tref ? tref : t1;
    if (final_mesh && o.colour_maps) {
      const std::string label = std::string(top ? "T_op" : tref ? "T_ref" : "T1") + who;
      const std::string prefix = k == 0 ? "" : "target_" + std::to_string(k) + "_";
      write_maps(*final_mesh, curvature_maps(*final_mesh), label, out, prefix, o, &written);
      if (t0) write_maps(*final_mesh, maps_against(*t0, *final_mesh, reference), label, out, prefix, o, &written);
    }
  }
  if (!s0 && !any_target_output)
    throw Error(ErrorKind::FileNotFound, run_dir.string() + ": no run output (T1, T_op, S0_aligned, frame_*) found");
  return written;
}

std::vector<fs::path> write_mesh_screenshots(const fs::path& mesh_file, const ScreenshotOptions& o) {
  const SurfaceMesh mesh = read_mesh(mesh_file);
  const fs::path out = o.output_dir.empty() ? mesh_file.parent_path() : o.output_dir;
  const std::string stem = mesh_file.stem().string();
  std::vector<fs::path> written;
  const fs::path shaded = out / (stem + ".png");
  render_to_png({{{surface(mesh, o)}, ""}}, render_options(o, mesh_file.filename().string()), shaded);
  written.push_back(shaded);
  write_maps(mesh, curvature_maps(mesh), stem, out, stem + "_", o, &written);
  std::optional<SurfaceMesh> reference;
  if (!o.reference.empty()) reference = read_mesh(o.reference);
  if (!o.rest.empty()) {
    const SurfaceMesh rest = read_mesh(o.rest);
    if (!(rest.num_vertices() == mesh.num_vertices() && rest.same_faces(mesh)))
      throw Error(ErrorKind::Mismatch, o.rest.string() + ": its faces differ from those of " + mesh_file.string());
    write_maps(mesh, maps_against(rest, mesh, reference), stem, out, stem + "_", o, &written);
  } else if (reference) {
    write_maps(mesh, {reference_error_map(mesh.V, reference->V)}, stem, out, stem + "_", o, &written);
  }
  return written;
}

}  // namespace cagex::vtk
