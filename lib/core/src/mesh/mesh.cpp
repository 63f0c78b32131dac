#include "cagex/mesh/mesh.h"

#include <algorithm>

#include "cagex/mesh/error.h"

namespace cagex {

void SurfaceMesh::add_face(const int* indices, int count) {
  face_vertices_.insert(face_vertices_.end(), indices, indices + count);
  face_start_.push_back(static_cast<int>(face_vertices_.size()));
}

void SurfaceMesh::reserve_faces(std::size_t faces, std::size_t corners) {
  face_start_.reserve(faces + 1);
  face_vertices_.reserve(corners);
}

void SurfaceMesh::clear_faces() {
  face_vertices_.clear();
  face_start_.assign(1, 0);
}

bool SurfaceMesh::is_triangle_mesh() const {
  for (int f = 0; f < num_faces(); ++f)
    if (face_size(f) != 3) return false;
  return true;
}

bool SurfaceMesh::is_quad_mesh() const {
  for (int f = 0; f < num_faces(); ++f)
    if (face_size(f) != 4) return false;
  return num_faces() > 0;
}

int SurfaceMesh::max_face_size() const {
  int m = 0;
  for (int f = 0; f < num_faces(); ++f) m = std::max(m, face_size(f));
  return m;
}

Eigen::MatrixX3i SurfaceMesh::triangles() const {
  Eigen::MatrixX3i F(num_faces(), 3);
  for (int f = 0; f < num_faces(); ++f) {
    if (face_size(f) != 3)
      throw Error(ErrorKind::InvalidArgument, "face " + std::to_string(f) + " has " +
                                                  std::to_string(face_size(f)) +
                                                  " vertices, a triangle mesh was expected");
    const FaceRef r = face(f);
    F.row(f) << r[0], r[1], r[2];
  }
  return F;
}

SurfaceMesh SurfaceMesh::from_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  SurfaceMesh m;
  m.V = V;
  m.reserve_faces(F.rows(), 3 * F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) m.add_face({F(f, 0), F(f, 1), F(f, 2)});
  return m;
}

Eigen::MatrixX3i triangulate(const SurfaceMesh& mesh, std::vector<int>* face_of_triangle) {
  int count = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) count += std::max(0, mesh.face_size(f) - 2);
  Eigen::MatrixX3i T(count, 3);
  if (face_of_triangle) face_of_triangle->resize(count);
  int t = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef r = mesh.face(f);
    for (int k = 1; k + 1 < r.size; ++k, ++t) {
      T.row(t) << r[0], r[k], r[k + 1];
      if (face_of_triangle) (*face_of_triangle)[t] = f;
    }
  }
  return T;
}

double bounding_box_diagonal(const Eigen::MatrixX3d& V) {
  if (V.rows() == 0) return 0.0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

Eigen::MatrixX2i mesh_edges(const SurfaceMesh& mesh, bool with_polygon_diagonals) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<std::size_t>(mesh.num_corners()) * (with_polygon_diagonals ? 2 : 1));
  auto add = [&edges](int a, int b) {
    if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
  };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef face = mesh.face(f);
    for (int i = 0; i < face.size; ++i) add(face[i], face[(i + 1) % face.size]);
    if (with_polygon_diagonals)
      for (int k = 2; k + 1 < face.size; ++k) add(face[0], face[k]);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Eigen::MatrixX2i E(static_cast<int>(edges.size()), 2);
  for (std::size_t e = 0; e < edges.size(); ++e) E.row(static_cast<int>(e)) << edges[e].first, edges[e].second;
  return E;
}

}  // namespace cagex
