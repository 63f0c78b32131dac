#include "cagex/pipeline/run_info.h"

#include <ctime>
#include <fstream>
#include <thread>

#include "cagex/mesh/validate.h"

#ifndef CAGEX_VERSION
#error "CAGEX_VERSION must be defined by the build (the CMake project version)"
#endif

namespace cagex {

const char* program_version() { return CAGEX_VERSION; }

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(colon + 1);
    const auto first = name.find_first_not_of(" \t");
    return first == std::string::npos ? std::string() : name.substr(first);
  }
  return {};
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

nlohmann::json run_info_json(int threads_requested) {
  return {{"program", "cagex"},
          {"version", program_version()},
          {"date", utc_now()},
          {"machine",
           {{"cpu", cpu_model()},
            {"cores", static_cast<int>(std::thread::hardware_concurrency())},
            {"threads", threads_requested}}}};
}

nlohmann::json mesh_summary_json(const std::string& file, const SurfaceMesh& mesh) {
  const MeshReport r = validate(mesh);
  nlohmann::json sizes = nlohmann::json::object();
  int triangles = 0, quads = 0, polygons = 0;
  for (const auto& [size, count] : r.face_sizes) {
    sizes[std::to_string(size)] = count;
    (size == 3 ? triangles : size == 4 ? quads : polygons) += count;
  }
  return {{"file", file},
          {"vertices", r.num_vertices},
          {"faces", r.num_faces},
          {"edges", r.num_edges},
          {"face_sizes", sizes},
          {"triangles", triangles},
          {"quads", quads},
          {"polygons", polygons},
          {"components", r.num_components},
          {"boundary_edges", r.num_boundary_edges},
          {"boundary_loops", r.num_boundary_loops},
          {"closed", r.closed},
          {"genus", r.genus ? nlohmann::json(*r.genus) : nlohmann::json()},
          {"non_manifold_edges", r.num_non_manifold_edges},
          {"non_manifold_vertices", r.num_non_manifold_vertices},
          {"degenerate_faces", r.num_degenerate_faces}};
}

}  // namespace cagex
