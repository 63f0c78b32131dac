// Cotangent and polygon Laplacians (see laplacian.h for the references).
#include "cagex/shape/laplacian.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cagex/mesh/error.h"

namespace cagex {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// cot of the angle at corner o of triangle (o, p, q); false for a degenerate
// triangle (area below a relative threshold), which then contributes nothing.
bool corner_cotangents(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       double cot[3]) {
  const Eigen::Vector3d ab = b - a, bc = c - b, ca = a - c;
  const double area2 = ab.cross(-ca).norm();
  const double scale = std::max({ab.squaredNorm(), bc.squaredNorm(), ca.squaredNorm()});
  if (!(area2 > 1e-12 * scale)) return false;
  cot[0] = ab.dot(-ca) / area2;  // at a
  cot[1] = bc.dot(-ab) / area2;  // at b
  cot[2] = ca.dot(-bc) / area2;  // at c
  return true;
}

// Adds the cotangent stiffness of triangle (i, j, k) (local indices into Sl;
// a fixed-size 3 by 3 for plain triangles, so the common case allocates nothing).
template <typename Matrix>
void add_triangle_stiffness(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c, int i, int j, int k, Matrix& Sl) {
  double cot[3];
  if (!corner_cotangents(a, b, c, cot)) return;
  const int idx[3] = {i, j, k};
  for (int corner = 0; corner < 3; ++corner) {
    // The edge opposite this corner.
    const int p = idx[(corner + 1) % 3], q = idx[(corner + 2) % 3];
    const double w = 0.5 * cot[corner];
    Sl(p, q) -= w;
    Sl(q, p) -= w;
    Sl(p, p) += w;
    Sl(q, q) += w;
  }
}

// Bunge et al. 2020, Eq. 3: the virtual vertex minimising the sum of squared
// fan-triangle areas, as the affine combination of the corners with the
// Polygons with more corners than this get the sparse approximation in
// stiffness_matrix (the exact operator is dense per face).
constexpr int kMaxDensePolygon = 256;

// smallest norm. X  n by 3 corner positions; returns the n weights.
Eigen::VectorXd virtual_vertex_weights(const Eigen::MatrixX3d& X) {
  const int n = static_cast<int>(X.rows());
  const Eigen::RowVector3d centroid = X.colwise().mean();
  // Centred and scaled to unit size, so that the rank decisions below do not
  // depend on the model's units (the weights are invariant to both).
  Eigen::MatrixX3d Y = X.rowwise() - centroid;
  const double size = Y.cwiseAbs().maxCoeff();
  if (size > 0) Y /= size;
  // Area vector of fan triangle i: y_i x y_i+1 + (y_i+1 - y_i) x f = c_i + [d_i]x f.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d yi = Y.row(i), yj = Y.row((i + 1) % n);
    const Eigen::Vector3d c = yi.cross(yj), d = yj - yi;
    Eigen::Matrix3d D;
    D << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
    A += D.transpose() * D;
    rhs -= D.transpose() * c;
  }
  // A small relative shift keeps A invertible for a collinear polygon (there
  // the virtual vertex goes to the centroid), and keeps the result a smooth
  // function of the corners (no rank decisions, so no dependence on units).
  A.diagonal().array() += 1e-12 * A.trace() + 1e-300;
  const Eigen::Vector3d f = A.ldlt().solve(rhs);
  // Min-norm w with Y^T w = f and sum w = 1: w = C^T (C C^T + eps I)^-1 (f, 1).
  Eigen::MatrixXd C(4, n);
  C.topRows(3) = Y.transpose();
  C.row(3).setOnes();
  Eigen::Vector4d b;
  b << f, 1.0;
  Eigen::Matrix4d G = C * C.transpose();
  G.diagonal().array() += 1e-8 * G.trace();
  Eigen::VectorXd w = C.transpose() * G.ldlt().solve(b);
  const double sum = w.sum();
  if (!(std::abs(sum) > 1e-12) || !w.allFinite()) return Eigen::VectorXd::Constant(n, 1.0 / n);
  return w / sum;
}

}  // namespace

Eigen::SparseMatrix<double> stiffness_matrix(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V) {
  const int nv = mesh.num_vertices();
  if (V.rows() != nv)
    throw Error(ErrorKind::Mismatch, "stiffness_matrix: positions have " + std::to_string(V.rows()) +
                                         " rows, the mesh has " + std::to_string(nv) + " vertices");
  Triplets triplets;
  triplets.reserve(static_cast<std::size_t>(mesh.num_corners()) * 6);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef face = mesh.face(f);
    const int n = face.size;
    if (n < 3) continue;
    if (n == 3) {
      Eigen::Matrix3d Sl = Eigen::Matrix3d::Zero();
      add_triangle_stiffness(V.row(face[0]), V.row(face[1]), V.row(face[2]), 0, 1, 2, Sl);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (Sl(i, j) != 0.0) triplets.emplace_back(face[i], face[j], Sl(i, j));
      continue;
    }
    // Polygon: refined fan around the virtual vertex (local index n), then
    // prolongate, S_f = P^T S_fan P (Bunge et al. 2020, Eq. 6).
    Eigen::MatrixX3d X(n, 3);
    for (int i = 0; i < n; ++i) X.row(i) = V.row(face[i]);
    const Eigen::VectorXd w = virtual_vertex_weights(X);
    const Eigen::Vector3d xf = X.transpose() * w;
    if (n > kMaxDensePolygon) {
      // S_f couples every pair of corners (n^2 entries: a 20000-gon cap
      // would need 4e8 and its n^3 product never ends). Beyond this size
      // keep the fan's boundary edges only: S_f' = A + diag(b) with S_fan =
      // [A b; b^T c], i.e. the virtual vertex's coupling dropped, rows still
      // summing to zero (a sparse cycle Laplacian with the fan's weights).
      for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        Eigen::Matrix3d St = Eigen::Matrix3d::Zero();
        add_triangle_stiffness(X.row(i), X.row(j), xf, 0, 1, 2, St);
        // A's entries of this fan triangle, and b's (the spokes to the
        // virtual vertex) moved onto the diagonal.
        triplets.emplace_back(face[i], face[i], St(0, 0) + St(0, 2));
        triplets.emplace_back(face[j], face[j], St(1, 1) + St(1, 2));
        if (St(0, 1) != 0.0) {
          triplets.emplace_back(face[i], face[j], St(0, 1));
          triplets.emplace_back(face[j], face[i], St(1, 0));
        }
      }
      continue;
    }
    Eigen::MatrixXd Sl = Eigen::MatrixXd::Zero(n + 1, n + 1);
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      add_triangle_stiffness(X.row(i), X.row(j), xf, i, j, n, Sl);
    }
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n + 1, n);
    P.topRows(n).setIdentity();
    P.row(n) = w.transpose();
    const Eigen::MatrixXd Sf = P.transpose() * Sl * P;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (Sf(i, j) != 0.0) triplets.emplace_back(face[i], face[j], Sf(i, j));
  }
  Eigen::SparseMatrix<double> S(nv, nv);
  S.setFromTriplets(triplets.begin(), triplets.end());
  return S;
}

Eigen::SparseMatrix<double> row_normalized_laplacian(const SurfaceMesh& mesh,
                                                     const LaplacianOptions& options) {
  const int nv = mesh.num_vertices();
  // Row-major copy of S: rows are what we normalise.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> S = stiffness_matrix(mesh, mesh.V);
  // Mesh neighbours, for the uniform fallback.
  const Eigen::MatrixX2i E = mesh_edges(mesh);
  std::vector<std::vector<int>> neighbours(nv);
  for (int e = 0; e < E.rows(); ++e) {
    neighbours[E(e, 0)].push_back(E(e, 1));
    neighbours[E(e, 1)].push_back(E(e, 0));
  }
  Triplets triplets;
  triplets.reserve(static_cast<std::size_t>(S.nonZeros()) + nv);
  std::vector<std::pair<int, double>> row;
  for (int v = 0; v < nv; ++v) {
    row.clear();
    double abs_sum = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(S, v); it; ++it) {
      if (it.col() == v) continue;
      row.emplace_back(static_cast<int>(it.col()), -it.value());
      abs_sum += std::abs(it.value());
    }
    double sum = 0;
    if (!row.empty() && abs_sum > 0) {
      // Clamp: negative (obtuse) weights become a small positive fraction of the mean.
      const double floor = options.clamp_fraction * abs_sum / static_cast<double>(row.size());
      for (auto& [j, w] : row) {
        w = std::max(w, floor);
        sum += w;
      }
    }
    if (!(sum > 0)) {
      row.clear();
      for (int j : neighbours[v]) row.emplace_back(j, 1.0);
      sum = static_cast<double>(row.size());
    }
    if (row.empty()) continue;  // isolated vertex: zero row
    triplets.emplace_back(v, v, -1.0);
    for (const auto& [j, w] : row) triplets.emplace_back(v, j, w / sum);
  }
  Eigen::SparseMatrix<double> L(nv, nv);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

Eigen::MatrixX3d vertex_normals(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef face = mesh.face(f);
    // Vector area of the polygon: 1/2 sum x_i x x_i+1.
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    for (int i = 0; i < face.size; ++i)
      area += Eigen::Vector3d(V.row(face[i])).cross(Eigen::Vector3d(V.row(face[(i + 1) % face.size])));
    area *= 0.5;
    for (int i = 0; i < face.size; ++i) N.row(face[i]) += area.transpose();
  }
  for (int v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0) N.row(v) /= len;
  }
  return N;
}

}  // namespace cagex
