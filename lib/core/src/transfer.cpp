// Transfer (paper Eq. 4) and the checks of its failure case (paper Fig. 18).
#include "cagex/transfer.h"

#include "cagex/cage_builder.h"
#include "cagex/error.h"

namespace cagex {

Eigen::MatrixX3d transfer(const CageCoordinates& coords_t0, const Cage& rest_cage, const Eigen::MatrixX3d& deformed_V) {
  if (deformed_V.rows() != rest_cage.V.rows())
    throw Error(ErrorKind::Mismatch, "transfer: the deformed cage has " + std::to_string(deformed_V.rows()) +
                                         " vertices, the rest cage " + std::to_string(rest_cage.V.rows()));
  return deform(coords_t0, rest_cage, deformed_V);
}

namespace {
// Newell's method: the area vector of a planar or non-planar polygon.
Eigen::Vector3d newell_normal(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V, int f) {
  const FaceRef r = mesh.face(f);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int k = 0; k < r.size; ++k) {
    const Eigen::Vector3d a = V.row(r[k]), b = V.row(r[(k + 1) % r.size]);
    n.x() += (a.y() - b.y()) * (a.z() + b.z());
    n.y() += (a.z() - b.z()) * (a.x() + b.x());
    n.z() += (a.x() - b.x()) * (a.y() + b.y());
  }
  return n;
}
}  // namespace

std::vector<int> inverted_faces(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V1) {
  if (V1.rows() != mesh.V.rows())
    throw Error(ErrorKind::Mismatch, "inverted_faces: " + std::to_string(V1.rows()) + " positions for a mesh of " +
                                         std::to_string(mesh.V.rows()) + " vertices");
  std::vector<int> out;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d n0 = newell_normal(mesh, mesh.V, f), n1 = newell_normal(mesh, V1, f);
    if (n0.squaredNorm() == 0.0 || n1.squaredNorm() == 0.0) continue;
    if (n0.dot(n1) < 0.0) out.push_back(f);
  }
  return out;
}

TransferCheck check_transfer(const Cage& rest_cage, const Eigen::MatrixX3d& deformed_V, const SurfaceMesh& T0,
                             const Eigen::MatrixX3d& T1) {
  TransferCheck c;
  c.deformed_cage_self_intersections = count_self_intersections(deformed_V, rest_cage.F);
  c.inverted = inverted_faces(T0, T1);
  c.inverted_faces = static_cast<int>(c.inverted.size());
  c.outside_points = static_cast<int>(points_outside(rest_cage.V, rest_cage.F, T0.V).size());
  return c;
}

}  // namespace cagex
