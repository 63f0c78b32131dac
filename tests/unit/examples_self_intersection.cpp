// The only CGAL translation unit of the example tests (CGAL is slow to compile).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "examples_test_support.h"

namespace cagex::examples::test {

bool self_intersects(const SurfaceMesh& mesh) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  Mesh sm;
  std::vector<Mesh::Vertex_index> vertices;
  vertices.reserve(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i)
    vertices.push_back(sm.add_vertex(Kernel::Point_3(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2))));
  const Eigen::MatrixX3i F = triangulate(mesh);
  for (int f = 0; f < F.rows(); ++f)
    if (sm.add_face(vertices[F(f, 0)], vertices[F(f, 1)], vertices[F(f, 2)]) == Mesh::null_face())
      return true;  // not even a valid halfedge mesh: count it as a failure
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

}  // namespace cagex::examples::test
