// Discrete curvature per vertex (Meyer, Desbrun, Schroeder, Barr 2003,
// "Discrete Differential-Geometry Operators for Triangulated 2-Manifolds").
// Polygon faces are fan-triangulated internally; the values are per vertex of
// the mesh as given, so a quad mesh keeps its vertex indexing.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cagex/mesh/mesh.h"

namespace cagex {

struct VertexCurvature {
  // #V signed mean curvature H: half the length of the cotangent
  // mean-curvature normal (Meyer et al. Eq. 8), signed by the area-weighted
  // vertex normal, so a sphere of radius r with outward faces gives +1/r.
  Eigen::VectorXd mean;
  // #V Gaussian curvature K = (2 pi - sum of corner angles) / A_mixed
  // (Meyer et al. Eq. 9 and Fig. 4, mixed Voronoi area): 1/r^2 on a sphere.
  Eigen::VectorXd gaussian;
  // #V mixed Voronoi area A_mixed of each vertex (Meyer et al. Fig. 4).
  Eigen::VectorXd area;
  // #V true for vertices on an open boundary (or of no face). Their mean and
  // Gaussian curvature are set to 0: the interior formulas do not apply there.
  std::vector<bool> boundary;
};

// Mean and Gaussian curvature of every vertex. Degenerate triangles
// contribute nothing; an isolated vertex gets 0.
VertexCurvature vertex_curvature(const SurfaceMesh& mesh);

}  // namespace cagex
