// What a run's metrics.json says about where and on what it ran: the
// program and its version, the date, the machine (CPU, cores, threads used),
// and a topology summary of each input mesh (the validation report's
// counts). The report (cagex report) shows these; metrics_json writes them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "cagex/mesh/mesh.h"

namespace cagex {

// "0.1.0" (the CMake project version).
const char* program_version();

// {"program": "cagex", "version", "date" (UTC, ISO 8601, now), "machine":
// {"cpu" (the model name of /proc/cpuinfo, "" when unknown), "cores"
// (hardware threads), "threads" (threads asked for: 0 = all cores)}}.
nlohmann::json run_info_json(int threads_requested);

// The validation report (validate.h) of mesh, topology only, for an input
// file: {"file", "vertices", "faces", "edges", "face_sizes": {"3": n, ...},
// "triangles", "quads", "polygons" (faces of 5 or more corners),
// "components", "boundary_edges", "boundary_loops", "closed", "genus" (or
// null), "non_manifold_edges", "non_manifold_vertices", "degenerate_faces"}.
// mesh may be the input moved rigidly (S0 aligned, T1): the topology is the
// input's.
nlohmann::json mesh_summary_json(const std::string& file, const SurfaceMesh& mesh);

}  // namespace cagex
