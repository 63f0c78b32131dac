// The as-rigid-as-possible path of shape-space interpolation (see
// cagex/shape/interpolation.h): the start of the geodesic and a method of its own.
#include "interpolation_internal.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <unsupported/Eigen/FFT>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/rotation.h"
#include "cagex/shape/laplacian.h"
#include "sparse_cholesky.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace cagex::interpolation_internal {

// ---- as-rigid-as-possible ---------------------------------------------------

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Gradient-domain interpolation on the fan triangulation of P0: per triangle
// J = R S, J(t) = slerp(I, R, t) ((1 - t) I + t S), then per frame
// min sum_f sum_edges (cot/2) ||(x_i - x_j) - J_f(t) (p_i - p_j)||^2, i.e.
// S x = b(t) with the (exact) cotangent stiffness S of P0, one vertex per
// component removed, one factorisation for all frames; each component's
// centroid then moves linearly.
std::vector<Eigen::MatrixX3d> arap_path(const SurfaceMesh& mesh, const Eigen::MatrixX3d& P0,
                                        const Eigen::MatrixX3d& P1, int n, Progress* progress) {
  const int nv = static_cast<int>(P0.rows());
  const char* const stage = "interpolation (arap)";
  std::vector<Eigen::MatrixX3d> frames = linear_path(P0, P1, n, progress);
  if (n == 0) return frames;
  const Eigen::MatrixX3i F = triangulate(mesh);
  const int nf = static_cast<int>(F.rows());

  struct TriangleData {
    bool valid = false;
    double cot[3];
    Eigen::Quaterniond q;
    Eigen::Matrix3d S;
  };
  std::vector<TriangleData> tri(nf);
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(nv, 0);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(nf) * 12);
  for (int f = 0; f < nf; ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    used[a] = used[b] = used[c] = 1;
    parent[find_root(parent, a)] = find_root(parent, b);
    parent[find_root(parent, b)] = find_root(parent, c);
    const Eigen::Vector3d pa = P0.row(a), pb = P0.row(b), pc = P0.row(c);
    const Eigen::Vector3d e1 = pb - pa, e2 = pc - pa;
    const Eigen::Vector3d cr = e1.cross(e2);
    const double area2 = cr.norm();
    const double scale = std::max({e1.squaredNorm(), e2.squaredNorm(), (pc - pb).squaredNorm()});
    if (!(area2 > 1e-12 * scale)) continue;
    TriangleData& t = tri[f];
    t.valid = true;
    t.cot[0] = e1.dot(e2) / area2;
    t.cot[1] = (pa - pb).dot(pc - pb) / area2;
    t.cot[2] = (pa - pc).dot(pb - pc) / area2;
    // Deformation gradient with the normal scaled by sqrt(area) (Sumner and
    // Popovic 2004), so that it is a full-rank 3 by 3 map.
    const Eigen::Vector3d q1 = Eigen::Vector3d(P1.row(b)) - Eigen::Vector3d(P1.row(a));
    const Eigen::Vector3d q2 = Eigen::Vector3d(P1.row(c)) - Eigen::Vector3d(P1.row(a));
    const Eigen::Vector3d cq = q1.cross(q2);
    const double aq = cq.norm();
    Eigen::Matrix3d A0, A1;
    A0 << e1, e2, cr / std::sqrt(area2);
    A1 << q1, q2, (aq > 0 ? Eigen::Vector3d(cq / std::sqrt(aq)) : Eigen::Vector3d::Zero());
    const Eigen::Matrix3d J = A1 * A0.inverse();
    const PolarDecomposition polar = polar_decomposition(J);  // det R = +1
    const Eigen::Matrix3d& R = polar.R;
    t.S = polar.S;
    t.q = Eigen::Quaterniond(R);
    if (t.q.w() < 0) t.q.coeffs() *= -1;  // the shorter arc
    const int idx[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const int i = idx[(k + 1) % 3], j = idx[(k + 2) % 3];
      const double w = 0.5 * t.cot[k];
      triplets.emplace_back(i, i, w);
      triplets.emplace_back(j, j, w);
      triplets.emplace_back(i, j, -w);
      triplets.emplace_back(j, i, -w);
    }
  }
  // Reduced system: drop one vertex per component (and unused vertices).
  std::vector<int> reduced(nv, -1);
  std::vector<char> pinned_root(nv, 0);
  int nr = 0;
  for (int v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    const int root = find_root(parent, v);
    if (!pinned_root[root]) {
      pinned_root[root] = 1;  // v is this component's pinned vertex (placed at 0)
      continue;
    }
    reduced[v] = nr++;
  }
  std::vector<Eigen::Triplet<double>> rtrip;
  rtrip.reserve(triplets.size());
  for (const auto& tr : triplets)
    if (reduced[tr.row()] >= 0 && reduced[tr.col()] >= 0)
      rtrip.emplace_back(reduced[tr.row()], reduced[tr.col()], tr.value());
  Eigen::SparseMatrix<double> K(nr, nr);
  K.setFromTriplets(rtrip.begin(), rtrip.end());
  // A tiny relative shift keeps components made only of degenerate triangles solvable.
  double diag_mean = 0;
  for (int i = 0; i < nr; ++i) diag_mean += K.coeff(i, i);
  diag_mean = nr ? diag_mean / nr : 1.0;
  for (int i = 0; i < nr; ++i) K.coeffRef(i, i) += 1e-12 * (diag_mean > 0 ? diag_mean : 1.0);
  // Simplicial (no BLAS): it runs while the geodesic's supernodal
  // preconditioner factorises on the other core.
  detail::SparseCholesky cholesky(true, 1e300);
  if (nr > 0) {
    cholesky.analyze(K);
    if (!cholesky.factorize(K))
      throw Error(ErrorKind::NumericalFailure, "interpolate (arap): factorisation of the cotangent system failed");
  }
  // Component centroids.
  std::vector<int> comp_of(nv, -1);
  std::vector<int> comp_root;
  for (int v = 0; v < nv; ++v)
    if (used[v]) {
      const int root = find_root(parent, v);
      if (comp_of[root] < 0) {
        comp_of[root] = static_cast<int>(comp_root.size());
        comp_root.push_back(root);
      }
      comp_of[v] = comp_of[root];
    }
  const int nc = static_cast<int>(comp_root.size());
  Eigen::MatrixX3d c0 = Eigen::MatrixX3d::Zero(nc, 3), c1 = Eigen::MatrixX3d::Zero(nc, 3);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(nc);
  for (int v = 0; v < nv; ++v)
    if (comp_of[v] >= 0) {
      c0.row(comp_of[v]) += P0.row(v);
      c1.row(comp_of[v]) += P1.row(v);
      count(comp_of[v]) += 1;
    }
  for (int c = 0; c < nc; ++c) {
    c0.row(c) /= count(c);
    c1.row(c) /= count(c);
  }

  // Per batch of frames: the right-hand sides (in parallel, frame by frame),
  // then one solve with 3 columns per frame (each column is solved on its
  // own, so batching gives the same frames as one solve of all; it bounds
  // the work space to a batch instead of two more copies of every frame).
  Eigen::MatrixXd br, xr;
  for (int first = 1; first <= n; first += kFrameBatch) {
    const int batch = std::min(kFrameBatch, n + 1 - first);
    check_cancelled(progress, stage);
    br.resize(nr, 3 * batch);
    tbb::parallel_for(first, first + batch, [&](int i) {
      const double t = frame_time(i, n);
      Eigen::MatrixX3d b = Eigen::MatrixX3d::Zero(nv, 3);
      for (int f = 0; f < nf; ++f) {
        const TriangleData& td = tri[f];
        if (!td.valid) continue;
        const Eigen::Matrix3d Jt = Eigen::Quaterniond::Identity().slerp(t, td.q).toRotationMatrix() *
                                   ((1.0 - t) * Eigen::Matrix3d::Identity() + t * td.S);
        const int idx[3] = {F(f, 0), F(f, 1), F(f, 2)};
        for (int k = 0; k < 3; ++k) {
          const int p = idx[(k + 1) % 3], q = idx[(k + 2) % 3];
          const Eigen::RowVector3d g =
              0.5 * td.cot[k] * (Jt * (Eigen::Vector3d(P0.row(p)) - Eigen::Vector3d(P0.row(q)))).transpose();
          b.row(p) += g;
          b.row(q) -= g;
        }
      }
      for (int v = 0; v < nv; ++v)
        if (reduced[v] >= 0) br.block<1, 3>(reduced[v], 3 * (i - first)) = b.row(v);
    });
    check_cancelled(progress, stage);
    if (nr > 0) xr = cholesky.solve(br);
    else xr = br;
    for (int i = first; i < first + batch; ++i) {
      const double t = frame_time(i, n);
      Eigen::MatrixX3d& X = frames[i];  // unused vertices keep the linear position
      Eigen::MatrixX3d mean = Eigen::MatrixX3d::Zero(nc, 3);
      for (int v = 0; v < nv; ++v) {
        if (comp_of[v] < 0) continue;
        X.row(v) = reduced[v] >= 0 ? Eigen::RowVector3d(xr.block<1, 3>(reduced[v], 3 * (i - first)))
                                   : Eigen::RowVector3d::Zero();
        mean.row(comp_of[v]) += X.row(v);
      }
      for (int v = 0; v < nv; ++v) {
        if (comp_of[v] < 0) continue;
        const int c = comp_of[v];
        X.row(v) += (1.0 - t) * c0.row(c) + t * c1.row(c) - mean.row(c) / count(c);
      }
      report(progress, stage, double(i) / n);
    }
  }
  return frames;
}

}  // namespace cagex::interpolation_internal
