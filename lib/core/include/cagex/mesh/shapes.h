// Procedural shapes made by the code, never read from files: the sphere
// cages of the cage builder and the meshes of the tests.
#pragma once

#include <Eigen/Core>

namespace cagex {

struct TriangleMesh {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

// Unit icosphere: the icosahedron subdivided `levels` times, each edge's
// midpoint pushed to the sphere as it is made (10 * 4^levels + 2 vertices,
// 20 * 4^levels faces), faces counter-clockwise seen from outside.
TriangleMesh icosphere(int levels);

}  // namespace cagex
