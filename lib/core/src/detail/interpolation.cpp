// Shape-space interpolation: linear, as-rigid-as-possible and the geodesic of
// Kilian, Mitra, Pottmann 2007 (see interpolation.h).
#include "cagex/interpolation.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>

#include "cagex/error.h"
#include "cagex/laplacian.h"
#include "sparse_cholesky.h"

namespace cagex {
namespace {

using Clock = std::chrono::steady_clock;

double frame_time(int i, int n) { return static_cast<double>(i) / static_cast<double>(n + 1); }

std::vector<Eigen::MatrixX3d> linear_path(const Eigen::MatrixX3d& P0, const Eigen::MatrixX3d& P1, int n) {
  std::vector<Eigen::MatrixX3d> frames(n + 2);
  frames.front() = P0;
  frames.back() = P1;
  for (int i = 1; i <= n; ++i) {
    const double t = frame_time(i, n);
    frames[i] = (1.0 - t) * P0 + t * P1;
  }
  return frames;
}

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
  std::vector<Eigen::MatrixX3d> frames = linear_path(P0, P1, n);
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
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d U = svd.matrixU();
    Eigen::Vector3d sigma = svd.singularValues();
    const Eigen::Matrix3d W = svd.matrixV();
    if ((U * W.transpose()).determinant() < 0) {  // polar decomposition with det R = +1
      U.col(2) *= -1;
      sigma(2) *= -1;
    }
    const Eigen::Matrix3d R = U * W.transpose();
    t.S = W * sigma.asDiagonal() * W.transpose();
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
  detail::SparseCholesky cholesky;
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

  for (int i = 1; i <= n; ++i) {
    check_cancelled(progress, "interpolation (arap)");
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
    Eigen::MatrixXd br(nr, 3);
    for (int v = 0; v < nv; ++v)
      if (reduced[v] >= 0) br.row(reduced[v]) = b.row(v);
    const Eigen::MatrixXd xr = nr > 0 ? cholesky.solve(br) : br;
    Eigen::MatrixX3d& X = frames[i];  // unused vertices keep the linear position
    Eigen::MatrixX3d mean = Eigen::MatrixX3d::Zero(nc, 3);
    for (int v = 0; v < nv; ++v) {
      if (comp_of[v] < 0) continue;
      X.row(v) = reduced[v] >= 0 ? Eigen::RowVector3d(xr.row(reduced[v])) : Eigen::RowVector3d::Zero();
      mean.row(comp_of[v]) += X.row(v);
    }
    for (int v = 0; v < nv; ++v) {
      if (comp_of[v] < 0) continue;
      const int c = comp_of[v];
      X.row(v) += (1.0 - t) * c0.row(c) + t * c1.row(c) - mean.row(c) / count(c);
    }
    report(progress, "interpolation (arap)", double(i) / n);
  }
  return frames;
}

// ---- shape-space geodesic ----------------------------------------------------

// Per step i (frames i -> i+1) and edge (a, b), with e_k = p^k_a - p^k_b:
// two residuals <e_i, e_i+1 - e_i> and <e_i+1, e_i+1 - e_i> (the isometric
// metric at P_i and at P_i+1), plus sqrt(2 lambda) (X_i)_v for the L2 term.
double path_energy_impl(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                        const std::vector<Eigen::MatrixX3d>& frames, double lambda, bool midpoint) {
  double energy = 0;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    const Eigen::MatrixX3d& A = frames[i];
    const Eigen::MatrixX3d& B = frames[i + 1];
    for (int e = 0; e < E.rows(); ++e) {
      const Eigen::Vector3d ea = A.row(E(e, 0)) - A.row(E(e, 1));
      const Eigen::Vector3d eb = B.row(E(e, 0)) - B.row(E(e, 1));
      const Eigen::Vector3d d = eb - ea;
      if (midpoint) {
        const double r = 0.5 * (eb.squaredNorm() - ea.squaredNorm());  // <(ea + eb) / 2, d>
        energy += weight(e) * 2.0 * r * r;
      } else {
        const double r0 = ea.dot(d), r1 = eb.dot(d);
        energy += weight(e) * (r0 * r0 + r1 * r1);
      }
    }
    energy += 2.0 * lambda * (B - A).squaredNorm();
  }
  return energy;
}

// Per-edge weights 1 / lbar_e^2 with lbar_e^2 = (l_e(P0)^2 + l_e(P1)^2) / 2, so
// that each residual <e, X_e> / lbar^2 is a relative strain rate and short
// edges count as much as long ones (zero-length edges get weight 0).
Eigen::VectorXd edge_weights(const Eigen::MatrixX2i& E, const Eigen::MatrixX3d& P0, const Eigen::MatrixX3d& P1) {
  Eigen::VectorXd w(E.rows());
  for (int e = 0; e < E.rows(); ++e) {
    const double l2 = 0.5 * ((P0.row(E(e, 0)) - P0.row(E(e, 1))).squaredNorm() +
                             (P1.row(E(e, 0)) - P1.row(E(e, 1))).squaredNorm());
    w(e) = l2 > 0 ? 1.0 / (l2 * l2) : 0.0;
  }
  return w;
}

double mean_edge_length(const Eigen::MatrixX2i& E, const Eigen::MatrixX3d& V) {
  if (E.rows() == 0) return 0.0;
  double sum = 0;
  for (int e = 0; e < E.rows(); ++e) sum += (V.row(E(e, 0)) - V.row(E(e, 1))).norm();
  return sum / static_cast<double>(E.rows());
}

// Gauss-Newton over the n intermediate frames (3 V n unknowns). The normal
// matrix H = J^T J has a fixed block pattern: block (frame j, vertex v) couples
// to (frame j', vertex w) for |j - j'| <= 1 and w in {v} + N(v); it is built
// once, the symbolic factorisation is done once, and each iteration rewrites
// the values in place.
class GeodesicSolver {
 public:
  GeodesicSolver(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight, int nv, int n, double lambda,
                 bool midpoint)
      : E_(E), sqrt_weight_(weight.cwiseSqrt()), nv_(nv), n_(n), lambda_(lambda), midpoint_(midpoint) {
    nbr_.assign(nv, {});
    for (int v = 0; v < nv; ++v) nbr_[v].push_back(v);
    for (int e = 0; e < E.rows(); ++e) {
      nbr_[E(e, 0)].push_back(E(e, 1));
      nbr_[E(e, 1)].push_back(E(e, 0));
    }
    for (auto& list : nbr_) std::sort(list.begin(), list.end());
    // Positions inside the neighbour lists: (a in a), (b in a), (a in b), (b in b).
    pos_.resize(E.rows());
    for (int e = 0; e < E.rows(); ++e) {
      const int a = E(e, 0), b = E(e, 1);
      pos_[e] = {position(a, a), position(a, b), position(b, a), position(b, b)};
    }
    self_pos_.resize(nv);
    for (int v = 0; v < nv; ++v) self_pos_[v] = position(v, v);
    build_pattern();
  }

  // H and the gradient half g = J^T r at the current frames (frames[0] and
  // frames[n+1] fixed).
  void assemble(const std::vector<Eigen::MatrixX3d>& frames, Eigen::VectorXd& g, bool with_matrix = true) {
    with_matrix_ = with_matrix;
    if (with_matrix) std::fill(H_.valuePtr(), H_.valuePtr() + H_.nonZeros(), 0.0);
    g.setZero(3 * nv_ * n_);
    for (int i = 0; i <= n_; ++i) {
      const Eigen::MatrixX3d& A = frames[i];
      const Eigen::MatrixX3d& B = frames[i + 1];
      const int fa = i, fb = i + 1;  // frame numbers; variables are 1..n
      for (int e = 0; e < E_.rows(); ++e) {
        const Eigen::Vector3d ea = A.row(E_(e, 0)) - A.row(E_(e, 1));
        const Eigen::Vector3d eb = B.row(E_(e, 0)) - B.row(E_(e, 1));
        const Eigen::Vector3d d = eb - ea;
        // r0 = <ea, eb - ea>: d/dea = eb - 2 ea, d/deb = ea.
        // r1 = <eb, eb - ea>: d/dea = -eb,       d/deb = 2 eb - ea.
        double r0, r1;
        Eigen::Vector3d g0a, g0b, g1a, g1b;
        if (midpoint_) {
          // r = sqrt(2) <(ea + eb) / 2, eb - ea> = (|eb|^2 - |ea|^2) / sqrt(2).
          constexpr double s = 1.4142135623730951;
          r0 = s * 0.5 * (eb.squaredNorm() - ea.squaredNorm());
          g0a = -s * ea;
          g0b = s * eb;
          r1 = 0.0;
          g1a.setZero();
          g1b.setZero();
        } else {
          r0 = ea.dot(d);
          r1 = eb.dot(d);
          g0a = eb - 2.0 * ea;
          g0b = ea;
          g1a = -eb;
          g1b = 2.0 * eb - ea;
        }
        const double sw = sqrt_weight_(e);
        r0 *= sw;
        r1 *= sw;
        g0a *= sw;
        g0b *= sw;
        g1a *= sw;
        g1b *= sw;
        const Eigen::Matrix3d Maa = g0a * g0a.transpose() + g1a * g1a.transpose();
        const Eigen::Matrix3d Mab = g0a * g0b.transpose() + g1a * g1b.transpose();
        const Eigen::Matrix3d Mbb = g0b * g0b.transpose() + g1b * g1b.transpose();
        const Eigen::Vector3d ga = r0 * g0a + r1 * g1a, gb = r0 * g0b + r1 * g1b;
        if (fa >= 1) {
          add_edge_block(e, fa, fa, Maa);
          add_gradient(g, fa, e, ga);
        }
        if (fb <= n_) {
          add_edge_block(e, fb, fb, Mbb);
          add_gradient(g, fb, e, gb);
        }
        if (fa >= 1 && fb <= n_) {
          add_edge_block(e, fa, fb, Mab);
          add_edge_block(e, fb, fa, Mab.transpose());
        }
      }
      // L2 term 2 lambda ||B - A||^2 as residual sqrt(2 lambda) (B - A).
      const double w = 2.0 * lambda_;
      for (int v = 0; v < nv_; ++v) {
        const Eigen::Vector3d x = B.row(v) - A.row(v);
        if (fa >= 1) {
          add_block(fa, fa, v, self_pos_[v], w * Eigen::Matrix3d::Identity());
          add_vertex_gradient(g, fa, v, -w * x);
        }
        if (fb <= n_) {
          add_block(fb, fb, v, self_pos_[v], w * Eigen::Matrix3d::Identity());
          add_vertex_gradient(g, fb, v, w * x);
        }
        if (fa >= 1 && fb <= n_) {
          add_block(fa, fb, v, self_pos_[v], -w * Eigen::Matrix3d::Identity());
          add_block(fb, fa, v, self_pos_[v], -w * Eigen::Matrix3d::Identity());
        }
      }
    }
  }

  Eigen::SparseMatrix<double>& matrix() { return H_; }

 private:
  int position(int list_owner, int v) const {
    const auto& list = nbr_[list_owner];
    return static_cast<int>(std::lower_bound(list.begin(), list.end(), v) - list.begin());
  }
  int block_index(int frame, int v) const { return (frame - 1) * nv_ + v; }

  // Column-major scalar pattern: scalar column 3C+q (C = block (j, w)) holds,
  // for j' = j-1, j, j+1 (valid ones) and v in nbr(w), the rows 3(j', v) + 0..2.
  void build_pattern() {
    const long nb = static_cast<long>(nv_) * n_;
    const long ncols = 3 * nb;
    H_.resize(ncols, ncols);
    std::vector<int> outer(ncols + 1, 0);
    long nnz = 0;
    for (int j = 1; j <= n_; ++j)
      for (int w = 0; w < nv_; ++w) {
        const int frames_here = (j > 1) + 1 + (j < n_);
        const long col_nnz = 3L * frames_here * static_cast<long>(nbr_[w].size());
        for (int q = 0; q < 3; ++q) {
          outer[3 * block_index(j, w) + q] = static_cast<int>(nnz);
          nnz += col_nnz;
        }
      }
    outer[ncols] = static_cast<int>(nnz);
    H_.resizeNonZeros(nnz);
    std::copy(outer.begin(), outer.end(), H_.outerIndexPtr());
    int* inner = H_.innerIndexPtr();
    for (int j = 1; j <= n_; ++j)
      for (int w = 0; w < nv_; ++w)
        for (int q = 0; q < 3; ++q) {
          long k = outer[3 * block_index(j, w) + q];
          for (int jj = std::max(1, j - 1); jj <= std::min(n_, j + 1); ++jj)
            for (int v : nbr_[w])
              for (int r = 0; r < 3; ++r) inner[k++] = 3 * block_index(jj, v) + r;
        }
    std::fill(H_.valuePtr(), H_.valuePtr() + nnz, 0.0);
  }

  // Adds M to block (row frame jr, vertex v) x (column frame jc, vertex w),
  // where v sits at position p in nbr(w).
  void add_block(int jr, int jc, int w, int p, const Eigen::Matrix3d& M) {
    if (!with_matrix_) return;
    const int frame_rank = jr - std::max(1, jc - 1);
    const long offset = 3L * (frame_rank * static_cast<long>(nbr_[w].size()) + p);
    double* values = H_.valuePtr();
    const int* outer = H_.outerIndexPtr();
    const int col = 3 * block_index(jc, w);
    for (int q = 0; q < 3; ++q) {
      double* column = values + outer[col + q] + offset;
      for (int r = 0; r < 3; ++r) column[r] += M(r, q);
    }
  }
  // Edge (a, b): derivative wrt p_a is +d/de, wrt p_b is -d/de.
  void add_edge_block(int e, int jr, int jc, const Eigen::Matrix3d& M) {
    const auto& p = pos_[e];
    const int a = E_(e, 0), b = E_(e, 1);
    add_block(jr, jc, a, p[0], M);   // (a, a)
    add_block(jr, jc, a, p[1], -M);  // row b, column a
    add_block(jr, jc, b, p[2], -M);  // row a, column b
    add_block(jr, jc, b, p[3], M);   // (b, b)
  }
  void add_gradient(Eigen::VectorXd& g, int frame, int e, const Eigen::Vector3d& ge) const {
    add_vertex_gradient(g, frame, E_(e, 0), ge);
    add_vertex_gradient(g, frame, E_(e, 1), -ge);
  }
  void add_vertex_gradient(Eigen::VectorXd& g, int frame, int v, const Eigen::Vector3d& x) const {
    g.segment<3>(3L * block_index(frame, v)) += x;
  }

  const Eigen::MatrixX2i& E_;
  Eigen::VectorXd sqrt_weight_;
  int nv_, n_;
  double lambda_;
  bool midpoint_;
  bool with_matrix_ = true;
  std::vector<std::vector<int>> nbr_;
  std::vector<std::array<int, 4>> pos_;
  std::vector<int> self_pos_;
  Eigen::SparseMatrix<double> H_;
};

void geodesic_refine(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight, double lambda, std::vector<Eigen::MatrixX3d>& frames,
                     const InterpolationOptions& options, InterpolationResult& result,
                     Progress* progress) {
  const int n = static_cast<int>(frames.size()) - 2;
  const int nv = static_cast<int>(frames[0].rows());
  double energy = path_energy_impl(E, weight, frames, lambda, options.metric_at == PathMetric::Midpoint);
  result.energy.push_back(energy);
  if (n == 0) return;
  const bool midpoint = options.metric_at == PathMetric::Midpoint;
  GeodesicSolver solver(E, weight, nv, n, lambda, midpoint);
  detail::SparseCholesky cholesky(/*prefer_cholmod=*/false);
  bool analyzed = false;
  bool fresh_enough = false;
  Eigen::VectorXd g;
  std::vector<Eigen::MatrixX3d> trial(frames);
  const std::string stage = "interpolation (geodesic)";
  // The Gauss-Newton matrix changes slowly along the iterations: a
  // factorisation is reused (a descent direction as long as it is positive
  // definite) until a step needs heavy backtracking, then refreshed.
  bool fresh = false;
  for (int it = 0; it < options.max_iterations; ++it) {
    check_cancelled(progress, stage);
    const bool refactor = !analyzed || !fresh_enough;
    solver.assemble(frames, g, refactor);
    if (refactor) {
      Eigen::SparseMatrix<double>& H = solver.matrix();
      if (!analyzed) {
        cholesky.analyze(H);
        analyzed = true;
      }
      if (!cholesky.factorize(H))
        throw Error(ErrorKind::NumericalFailure,
                    "interpolate (geodesic): Gauss-Newton matrix not positive definite");
      ++result.factorizations;
    }
    fresh = refactor;
    const Eigen::VectorXd step = -cholesky.solve(g);
    // Backtracking (Armijo on the GN model: directional derivative 2 g.step).
    const double slope = 2.0 * g.dot(step);
    double alpha = 1.0;
    double trial_energy = energy;
    bool accepted = false;
    int halvings = 0;
    for (; halvings < 30; ++halvings) {
      for (int i = 1; i <= n; ++i)
        for (int v = 0; v < nv; ++v)
          trial[i].row(v) = frames[i].row(v) + alpha * step.segment<3>(3L * ((i - 1) * nv + v)).transpose();
      trial_energy = path_energy_impl(E, weight, trial, lambda, midpoint);
      if (slope < 0 && trial_energy <= energy + 1e-4 * alpha * slope) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted || !(trial_energy <= energy)) {
      if (fresh) break;  // even the exact Gauss-Newton step fails: converged
      fresh_enough = false;
      continue;
    }
    fresh_enough = halvings <= 1;
    const double change = (energy - trial_energy) / std::max(energy, 1e-300);
    std::swap(frames, trial);
    trial = frames;
    energy = trial_energy;
    result.energy.push_back(energy);
    ++result.iterations;
    report(progress, stage, double(it + 1) / options.max_iterations);
    if (change < options.relative_tolerance) {
      if (fresh) break;
      fresh_enough = false;  // confirm with a fresh Gauss-Newton step
    }
  }
}

// Umeyama 1991 similarity P1 ~ s R P0 + t, and its blend along the path.
struct Similarity {
  double s = 1;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero();  // centroid and its image
  // x -> s^t R(t) (x - c0) + c0 + t (c1 - c0)
  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& X, double t) const {
    const Eigen::Matrix3d M = std::pow(s, t) * Eigen::Quaterniond::Identity().slerp(t, q).toRotationMatrix();
    const Eigen::RowVector3d shift = (c0 + t * (c1 - c0)).transpose();
    return ((X.rowwise() - c0.transpose()) * M.transpose()).rowwise() + shift;
  }
};

Similarity fit_similarity(const Eigen::MatrixX3d& P0, const Eigen::MatrixX3d& P1) {
  Similarity sim;
  if (P0.rows() < 3) return sim;
  const Eigen::Matrix4d T = Eigen::umeyama(P0.transpose(), P1.transpose(), true);
  const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  const double s = std::cbrt(sR.determinant());
  if (!(s > 0) || !std::isfinite(s)) return sim;
  sim.s = s;
  sim.q = Eigen::Quaterniond(Eigen::Matrix3d(sR / s));
  sim.q.normalize();
  if (sim.q.w() < 0) sim.q.coeffs() *= -1;
  sim.c0 = P0.colwise().mean().transpose();
  sim.c1 = sR * sim.c0 + T.topRightCorner<3, 1>();
  return sim;
}

}  // namespace

const char* to_string(InterpolationMethod method) {
  switch (method) {
    case InterpolationMethod::Linear: return "linear";
    case InterpolationMethod::Arap: return "arap";
    case InterpolationMethod::Geodesic: return "geodesic";
  }
  return "unknown";
}

InterpolationMethod interpolation_method_from_string(const std::string& s) {
  if (s == "linear") return InterpolationMethod::Linear;
  if (s == "arap") return InterpolationMethod::Arap;
  if (s == "geodesic") return InterpolationMethod::Geodesic;
  throw Error(ErrorKind::InvalidArgument,
              "interpolation method '" + s + "' unknown (expected linear, arap or geodesic)");
}

double path_energy(const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames, double l2_weight,
                   PathMetric metric_at) {
  if (frames.empty()) return 0.0;
  const Eigen::MatrixX2i E = mesh_edges(mesh, true);
  const double h = mean_edge_length(E, frames.front());
  return path_energy_impl(E, edge_weights(E, frames.front(), frames.back()), frames,
                          h > 0 ? l2_weight / (h * h) : l2_weight, metric_at == PathMetric::Midpoint);
}

EdgeLengthDeviation edge_length_deviation(const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames) {
  EdgeLengthDeviation dev;
  if (frames.size() < 2) return dev;
  const Eigen::MatrixX2i E = mesh_edges(mesh);
  const int n = static_cast<int>(frames.size()) - 2;
  auto lengths = [&E](const Eigen::MatrixX3d& X) {
    Eigen::VectorXd l(E.rows());
    for (int e = 0; e < E.rows(); ++e) l(e) = (X.row(E(e, 0)) - X.row(E(e, 1))).norm();
    return l;
  };
  const Eigen::VectorXd l0 = lengths(frames.front()), l1 = lengths(frames.back());
  double sum = 0;
  long count = 0;
  for (int i = 0; i <= n + 1; ++i) {
    const double t = frame_time(i, n);
    const Eigen::VectorXd li = lengths(frames[i]);
    for (int e = 0; e < E.rows(); ++e) {
      const double target = (1.0 - t) * l0(e) + t * l1(e);
      if (!(target > 0)) continue;
      const double d = std::abs(li(e) - target) / target;
      dev.max = std::max(dev.max, d);
      sum += d;
      ++count;
    }
  }
  dev.mean = count ? sum / static_cast<double>(count) : 0.0;
  return dev;
}

InterpolationResult interpolate(const SurfaceMesh& P0, const Eigen::MatrixX3d& P1,
                                const InterpolationOptions& options, Progress* progress) {
  const auto start = Clock::now();
  const int nv = P0.num_vertices();
  if (P1.rows() != nv)
    throw Error(ErrorKind::Mismatch, "interpolate: P1 has " + std::to_string(P1.rows()) +
                                         " vertices, P0 has " + std::to_string(nv));
  if (options.frames < 0)
    throw Error(ErrorKind::InvalidArgument, "interpolate: frames must be >= 0, got " + std::to_string(options.frames));
  if (!(options.l2_weight > 0))
    throw Error(ErrorKind::InvalidArgument, "interpolate: l2_weight must be positive");
  const int n = options.frames;
  report(progress, "interpolation", 0.0);

  Similarity sim;
  Eigen::MatrixX3d target = P1;
  if (options.blend_rigid) {
    sim = fit_similarity(P0.V, P1);
    // P1 with the similarity taken out: s R (x - c0) + c1 = P1  =>  x = R^T (P1 - c1) / s + c0.
    const Eigen::Matrix3d R = sim.q.toRotationMatrix();
    target = (((P1.rowwise() - sim.c1.transpose()) * R) / sim.s).rowwise() + sim.c0.transpose();
  }

  InterpolationResult result;
  const Eigen::MatrixX2i E = mesh_edges(P0, true);
  const double h = mean_edge_length(E, P0.V);
  const double lambda = h > 0 ? options.l2_weight / (h * h) : options.l2_weight;
  const Eigen::VectorXd weight = edge_weights(E, P0.V, target);
  if (options.method == InterpolationMethod::Linear) {
    result.frames = linear_path(P0.V, target, n);
  } else {
    result.frames = arap_path(P0, P0.V, target, n, progress);
  }
  if (options.method == InterpolationMethod::Geodesic) {
    geodesic_refine(E, weight, lambda, result.frames, options, result, progress);
  }
  if (options.blend_rigid)
    for (int i = 1; i <= n; ++i) result.frames[i] = sim.apply(result.frames[i], frame_time(i, n));
  result.frames.front() = P0.V;
  result.frames.back() = P1;  // endpoints exact
  if (options.method != InterpolationMethod::Geodesic) {
    result.energy.push_back(path_energy_impl(E, weight, result.frames, lambda, options.metric_at == PathMetric::Midpoint));
  }
  const EdgeLengthDeviation dev = edge_length_deviation(P0, result.frames);
  result.edge_length_deviation_max = dev.max;
  result.edge_length_deviation_mean = dev.mean;
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  report(progress, "interpolation", 1.0);
  return result;
}

}  // namespace cagex
