// Helpers shared by the generator's translation units (not installed).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cagex/examples.h"

namespace cagex::examples {

// Approximate signed distance of one part at rest (negative inside).
double part_distance(const CreatureSpec& spec, const Part& part, const Eigen::Vector3d& p);

// Undirected edges of a polygon mesh, each once (i < j), sorted.
std::vector<std::pair<int, int>> unique_edges(const SurfaceMesh& mesh);

}  // namespace cagex::examples
