// Cage checks with exact predicates (CGAL): which points are inside a closed
// triangle mesh, and does a triangle mesh intersect itself.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>

#include <iterator>
#include <utility>
#include <vector>

#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/error.h"
#include "cgal_surface.h"

namespace cagex {

namespace cgal_internal {

CgalMesh to_cgal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  CgalMesh m;
  std::vector<CgalMesh::Vertex_index> vs;
  vs.reserve(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) vs.push_back(m.add_vertex(Point(V(i, 0), V(i, 1), V(i, 2))));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows())
        throw Error(ErrorKind::IndexOutOfRange, "cage: face " + std::to_string(f) + " refers to vertex " +
                                                    std::to_string(F(f, k)) + ", but the cage has " +
                                                    std::to_string(V.rows()) + " vertices");
    if (m.add_face(vs[F(f, 0)], vs[F(f, 1)], vs[F(f, 2)]) == CgalMesh::null_face())
      throw Error(ErrorKind::InvalidCage, "cage: face " + std::to_string(f) + " makes the surface non-manifold");
  }
  return m;
}

}  // namespace cgal_internal

using cgal_internal::CgalMesh;
using cgal_internal::Kernel;
using cgal_internal::Point;
using cgal_internal::to_cgal;

std::vector<int> points_outside(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P) {
  const CgalMesh m = to_cgal(V, F);
  CGAL::Side_of_triangle_mesh<CgalMesh, Kernel> inside(m);
  std::vector<int> out;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (inside(Point(P(i, 0), P(i, 1), P(i, 2))) != CGAL::ON_BOUNDED_SIDE) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<std::pair<int, int>> self_intersecting_faces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  CgalMesh m = to_cgal(V, F);  // faces keep their indices (to_cgal adds them in order)
  std::vector<std::pair<CgalMesh::Face_index, CgalMesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(m, std::back_inserter(pairs));
  std::vector<std::pair<int, int>> out;
  out.reserve(pairs.size());
  for (const auto& [a, b] : pairs) out.emplace_back(static_cast<int>(a.idx()), static_cast<int>(b.idx()));
  return out;
}

int count_self_intersections(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  try {
    return static_cast<int>(self_intersecting_faces(V, F).size());
  } catch (const Error&) {
    return -1;  // not a manifold surface: the test does not apply
  }
}

}  // namespace cagex
