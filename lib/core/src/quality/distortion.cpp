// Per-face and per-edge distortion between a rest and a deformed mesh, and the
// per-vertex error to a reference (architecture: "Quality measures").
#include "cagex/quality/distortion.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cagex/mesh/error.h"
#include "cagex/quality/folds.h"

namespace cagex {
namespace {

void require_same(const SurfaceMesh& rest, const SurfaceMesh& deformed, const char* what) {
  if (rest.num_vertices() != deformed.num_vertices() || !rest.same_faces(deformed))
    throw Error(ErrorKind::Mismatch,
                std::string(what) + ": rest mesh (" + std::to_string(rest.num_vertices()) +
                    " vertices, " + std::to_string(rest.num_faces()) + " faces) and deformed mesh (" +
                    std::to_string(deformed.num_vertices()) + " vertices, " +
                    std::to_string(deformed.num_faces()) + " faces) do not share their faces");
}

}  // namespace

Eigen::VectorXd face_area_log2_ratio(const SurfaceMesh& rest, const SurfaceMesh& deformed) {
  require_same(rest, deformed, "area ratio");
  const AreaBand band(rest, 0.0);
  Eigen::VectorXd out(rest.num_faces());
  for (int f = 0; f < rest.num_faces(); ++f) out[f] = band.log2_ratio(deformed.V, f);
  return out;
}

AreaBand::AreaBand(const SurfaceMesh& rest, double band)
    : rest_(rest), band_(band), rest_area_(static_cast<std::size_t>(rest.num_faces())) {
  const double d = bounding_box_diagonal(rest.V);
  tiny_ = 1e-14 * d * d;  // degenerate rest faces get 0
  for (int f = 0; f < rest.num_faces(); ++f)
    rest_area_[static_cast<std::size_t>(f)] = face_vector_area(rest.V, rest.face(f)).norm();
}

double AreaBand::log2_ratio(const Eigen::MatrixX3d& Y, int f) const {
  const double a0 = rest_area_[static_cast<std::size_t>(f)];
  return a0 > tiny_ ? std::log2(std::max(face_vector_area(Y, rest_.face(f)).norm(), tiny_) / a0) : 0.0;
}

double AreaBand::excess(const Eigen::MatrixX3d& Y, int f) const {
  return std::max(0.0, std::abs(log2_ratio(Y, f)) - band_);
}

double AreaBand::cost(const Eigen::MatrixX3d& Y, const std::vector<int>& faces) const {
  double c = 0;
  for (int f : faces) {
    const double e = excess(Y, f);
    if (e > 0) c += 1.0 + e;
  }
  return c;
}

Eigen::VectorXd conformal_distortion(const SurfaceMesh& rest, const SurfaceMesh& deformed) {
  require_same(rest, deformed, "conformal distortion");
  std::vector<int> face_of;
  const Eigen::MatrixX3i T = triangulate(rest, &face_of);
  const double d = bounding_box_diagonal(rest.V);
  const double tiny = 1e-14 * d * d;
  Eigen::VectorXd weighted = Eigen::VectorXd::Zero(rest.num_faces());
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(rest.num_faces());
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const Eigen::Vector3d p0 = rest.V.row(T(t, 0)), p1 = rest.V.row(T(t, 1)), p2 = rest.V.row(T(t, 2));
    const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
    const double area = 0.5 * e1.cross(e2).norm();
    if (!(area > tiny)) continue;
    // Rest triangle in its own orthonormal 2D frame (u along e1).
    const Eigen::Vector3d u = e1.normalized();
    const Eigen::Vector3d w = (e2 - e2.dot(u) * u).normalized();
    Eigen::Matrix2d R;  // columns: e1, e2 in 2D
    R << e1.norm(), e2.dot(u), 0.0, e2.dot(w);
    Eigen::Matrix<double, 3, 2> D;  // columns: deformed e1, e2
    D.col(0) = (deformed.V.row(T(t, 1)) - deformed.V.row(T(t, 0))).transpose();
    D.col(1) = (deformed.V.row(T(t, 2)) - deformed.V.row(T(t, 0))).transpose();
    const Eigen::Matrix<double, 3, 2> J = D * R.inverse();  // deformation gradient
    const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>(J).singularValues();
    const double ratio = s[1] > 0.0 ? s[0] / s[1] : std::numeric_limits<double>::infinity();
    weighted[face_of[t]] += area * std::min(ratio, 1e12);
    weight[face_of[t]] += area;
  }
  Eigen::VectorXd out(rest.num_faces());
  for (int f = 0; f < rest.num_faces(); ++f) out[f] = weight[f] > 0.0 ? weighted[f] / weight[f] : 1.0;
  return out;
}

EdgeLengthChange edge_length_change(const SurfaceMesh& rest, const SurfaceMesh& deformed) {
  require_same(rest, deformed, "edge length change");
  EdgeLengthChange out;
  out.edges = mesh_edges(rest);
  out.per_edge.resize(out.edges.rows());
  out.per_vertex = Eigen::VectorXd::Zero(rest.num_vertices());
  const double tiny = 1e-12 * bounding_box_diagonal(rest.V);
  for (Eigen::Index e = 0; e < out.edges.rows(); ++e) {
    const int a = out.edges(e, 0), b = out.edges(e, 1);
    const double l0 = (rest.V.row(a) - rest.V.row(b)).norm();
    const double l1 = (deformed.V.row(a) - deformed.V.row(b)).norm();
    const double c = l0 > tiny ? l1 / l0 - 1.0 : 0.0;
    out.per_edge[e] = c;
    for (int v : {a, b})
      if (std::abs(c) > std::abs(out.per_vertex[v])) out.per_vertex[v] = c;
  }
  return out;
}

std::vector<int> folded_faces(const SurfaceMesh& rest, const SurfaceMesh& deformed) {
  require_same(rest, deformed, "inverted faces");
  return inverted_faces(rest, deformed.V);
}

Eigen::VectorXd vertex_reference_error(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& reference) {
  if (V.rows() != reference.rows())
    throw Error(ErrorKind::Mismatch, "reference error: mesh has " + std::to_string(V.rows()) +
                                         " vertices, reference has " + std::to_string(reference.rows()));
  const double diag = bounding_box_diagonal(reference);
  if (!(diag > 0.0))
    throw Error(ErrorKind::InvalidArgument, "reference error: reference has a zero-size bounding box");
  return (V - reference).rowwise().norm() / diag;
}

ReferenceError reference_error(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& reference) {
  const Eigen::VectorXd e = vertex_reference_error(V, reference);
  ReferenceError r;
  if (e.size() == 0) return r;
  r.rms = std::sqrt(e.squaredNorm() / static_cast<double>(e.size()));
  r.max = e.maxCoeff();
  const Eigen::MatrixX3d D = V - reference;
  const Eigen::MatrixX3d Dc = D.rowwise() - D.colwise().mean();
  r.rms_offset_removed =
      std::sqrt(Dc.rowwise().squaredNorm().mean()) / bounding_box_diagonal(reference);
  return r;
}

}  // namespace cagex
