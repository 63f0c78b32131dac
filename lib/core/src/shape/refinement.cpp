// Shape-preserving refinement: ARAP towards T0 with a weak pull to T1, one
// factorisation, and a local fold repair (see refinement.h).
#include "cagex/shape/refinement.h"

#include <algorithm>
#include <iterator>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>

#include "cagex/mesh/error.h"
#include "cagex/quality/distortion.h"
#include "cagex/quality/folds.h"
#include "cagex/mesh/rotation.h"
#include "sparse_cholesky.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace cagex {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
const char* const kStage = "refinement";

template <class Body>
void parallel_rows(int n, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 2048), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) body(i);
  });
}

// Symmetric ARAP weights w_ij > 0 (off-diagonal only, row-major): -S_ij of
// the stiffness matrix (cotangent / polygon Laplacian), clamped from below to
// clamp_fraction of the mean absolute weight of rows i and j (obtuse
// triangles' negative weights would make the energy indefinite).
RowSparse arap_weights(const SurfaceMesh& T0, const LaplacianOptions& options) {
  const RowSparse S = stiffness_matrix(T0, T0.V);
  const int nv = T0.num_vertices();
  Eigen::VectorXd mean_abs = Eigen::VectorXd::Zero(nv);
  for (int i = 0; i < nv; ++i) {
    int count = 0;
    for (RowSparse::InnerIterator it(S, i); it; ++it)
      if (it.col() != i) mean_abs(i) += std::abs(it.value()), ++count;
    if (count) mean_abs(i) /= count;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(S.nonZeros()));
  for (int i = 0; i < nv; ++i)
    for (RowSparse::InnerIterator it(S, i); it; ++it) {
      const int j = static_cast<int>(it.col());
      if (j == i) continue;
      const double floor = options.clamp_fraction * 0.5 * (mean_abs(i) + mean_abs(j));
      const double w = std::max(-it.value(), floor);
      if (w > 0) triplets.emplace_back(i, j, w);
    }
  RowSparse W(nv, nv);
  W.setFromTriplets(triplets.begin(), triplets.end());
  return W;
}

// The ARAP part of the energy and the rotations: for every vertex in rows
// (all when empty), R_i = polar(sum_j w_ij e'_ij e_ij^T) and
// E_i = sum_j w_ij |e'_ij - R_i e_ij|^2 = sum w |e'|^2 - 2 tr(R_i^T S_i) + sum w |e|^2.
// Positions stored by rows (a vertex's three coordinates together): the
// local step gathers every neighbour's row.
using RowPositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct ArapTerms {
  const RowSparse& W;
  RowPositions P;          // rest positions
  Eigen::VectorXd rest_sq; // sum_j w_ij |p_i - p_j|^2

  ArapTerms(const RowSparse& w, const Eigen::MatrixX3d& p) : W(w), P(p), rest_sq(p.rows()) {
    parallel_rows(static_cast<int>(P.rows()), [&](int i) {
      double s = 0;
      for (RowSparse::InnerIterator it(W, i); it; ++it) s += it.value() * (P.row(i) - P.row(it.col())).squaredNorm();
      rest_sq(i) = s;
    });
  }

  // X: Eigen::MatrixX3d or RowPositions (the same arithmetic either way).
  template <class Positions>
  void rotation(int i, const Positions& X, std::vector<Eigen::Matrix3d>& R, Eigen::VectorXd& E) const {
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    double deformed_sq = 0;
    for (RowSparse::InnerIterator it(W, i); it; ++it) {
      const Eigen::Vector3d e = (X.row(i) - X.row(it.col())).transpose();
      const Eigen::Vector3d e0 = (P.row(i) - P.row(it.col())).transpose();
      C.noalias() += it.value() * e * e0.transpose();
      deformed_sq += it.value() * e.squaredNorm();
    }
    R[i] = nearest_rotation(C, 0.5 * (deformed_sq + rest_sq(i)));
    E(i) = std::max(0.0, deformed_sq - 2.0 * (R[i].transpose() * C).trace() + rest_sq(i));
  }

  // b_i = sum_j w_ij (R_i + R_j) / 2 (p_i - p_j).
  Eigen::RowVector3d rhs(int i, const std::vector<Eigen::Matrix3d>& R) const {
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (RowSparse::InnerIterator it(W, i); it; ++it) {
      const Eigen::Vector3d e0 = (P.row(i) - P.row(it.col())).transpose();
      b.noalias() += (0.5 * it.value()) * ((R[i] + R[it.col()]) * e0);
    }
    return b.transpose();
  }
};

double sum_in_order(const Eigen::VectorXd& v) {
  double s = 0;  // serial: the same bits on every run and thread count
  for (Eigen::Index i = 0; i < v.size(); ++i) s += v(i);
  return s;
}

// The pull weights lambda_i = weight * A_i / A: A_i the vertex's area (a
// third of its triangles', a polygon's shared by its corners), A the total,
// so that the pull is weight times the area-weighted mean squared distance
// to T1, the same continuous energy at every resolution (a fixed lambda per
// vertex would pull a mesh of 4x as many vertices 4x as hard against the
// same ARAP energy). A vertex without area gets a thousandth of the mean.
Eigen::VectorXd pull_weights(const SurfaceMesh& T0, double weight) {
  const int nv = T0.num_vertices();
  Eigen::VectorXd area = Eigen::VectorXd::Zero(nv);
  for (int f = 0; f < T0.num_faces(); ++f) {
    const FaceRef face = T0.face(f);
    const double a = face_vector_area(T0.V, face).norm() / face.size;
    for (int v : face) area(v) += a;
  }
  const double total = area.sum();
  if (!(total > 0)) return Eigen::VectorXd::Constant(nv, weight / std::max(nv, 1));
  const double floor = 1e-3 * total / nv;
  for (int v = 0; v < nv; ++v) area(v) = std::max(area(v), floor);
  return weight * area / area.sum();
}

double pull_energy(const Eigen::VectorXd& lambda, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1) {
  double s = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) s += lambda(i) * (X.row(i) - T1.row(i)).squaredNorm();
  return s;
}

// 2 K + diag(lambda) over the vertices in index (index[v] = row, -1: not in
// the system), K the weighted graph Laplacian of W.
Eigen::SparseMatrix<double> system_matrix(const RowSparse& W, const std::vector<int>& vertices,
                                          const std::vector<int>& index, const Eigen::VectorXd& lambda) {
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t r = 0; r < vertices.size(); ++r) {
    const int i = vertices[r];
    double diagonal = lambda(i);
    for (RowSparse::InnerIterator it(W, i); it; ++it) {
      diagonal += 2.0 * it.value();
      const int c = index[it.col()];
      if (c >= 0) t.emplace_back(static_cast<int>(r), c, -2.0 * it.value());
    }
    t.emplace_back(static_cast<int>(r), static_cast<int>(r), diagonal);
  }
  const int n = static_cast<int>(vertices.size());
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

void factorize(detail::SparseCholesky& cholesky, const Eigen::SparseMatrix<double>& A, const char* what) {
  cholesky.analyze(A);
  if (!cholesky.factorize(A))
    throw Error(ErrorKind::NumericalFailure, std::string("refine_shape: factorisation of 2 K + lambda I failed (") +
                                                 what + ", " + std::to_string(A.rows()) + " unknowns)");
}

// Vertex adjacency of the weights (who shares an energy term).
std::vector<int> grow_rings(const RowSparse& W, std::vector<int> seed, int rings, std::vector<char>& in_set) {
  const int nv = static_cast<int>(W.rows());
  in_set.assign(nv, 0);
  for (int v : seed) in_set[v] = 1;
  std::vector<int> frontier = seed;
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int v : frontier)
      for (RowSparse::InnerIterator it(W, v); it; ++it)
        if (!in_set[it.col()]) in_set[it.col()] = 1, next.push_back(static_cast<int>(it.col()));
    seed.insert(seed.end(), next.begin(), next.end());
    frontier = std::move(next);
  }
  std::sort(seed.begin(), seed.end());
  return seed;
}

// The vertices of the given faces, sorted, each once.
std::vector<int> face_vertices(const SurfaceMesh& mesh, const std::vector<int>& faces) {
  std::vector<int> vertices;
  for (int f : faces)
    for (int v : mesh.face(f)) vertices.push_back(v);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

// One repair attempt on the faces in folded: the core (the folded faces'
// vertices grown by rings) is re-placed by T0's core under the best rigid
// motion of each connected piece's border (the vertices just outside), then
// `iterations` ARAP steps of the whole energy with everything outside the
// core held fixed.
// X: the current positions on entry; on return the core's rows are the
// repair's (the rest untouched). Rot, E: #V-sized workspace (only the
// region's entries are written and read). bordered: false when a piece of
// the core has fewer than 3 border vertices (a whole component, or a piece
// hanging on 1 or 2: no rigid motion to place it by; left where it was).
void repair_region_in_place(const SurfaceMesh& T0, const RowSparse& W, const ArapTerms& terms, Eigen::MatrixX3d& X,
                            const Eigen::MatrixX3d& T1, const Eigen::VectorXd& lambda, const std::vector<int>& folded,
                            int rings, int iterations, std::vector<int>& core_out, std::vector<Eigen::Matrix3d>& Rot,
                            Eigen::VectorXd& E, bool* bordered = nullptr) {
  const int nv = T0.num_vertices();
  std::vector<char> in_core;
  const std::vector<int> core = grow_rings(W, face_vertices(T0, folded), rings, in_core);
  std::vector<int> index(nv, -1);
  for (std::size_t r = 0; r < core.size(); ++r) index[core[r]] = static_cast<int>(r);

  // Connected pieces of the core, each re-placed rigidly onto its border.
  std::vector<int> piece(nv, -1);
  int pieces = 0;
  for (int s : core) {
    if (piece[s] >= 0) continue;
    std::vector<int> members{s}, border;
    piece[s] = pieces;
    for (std::size_t k = 0; k < members.size(); ++k)
      for (RowSparse::InnerIterator it(W, members[k]); it; ++it) {
        const int j = static_cast<int>(it.col());
        if (!in_core[j]) border.push_back(j);
        else if (piece[j] < 0) piece[j] = pieces, members.push_back(j);
      }
    ++pieces;
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
    if (border.size() < 3) {  // a whole component: keep its positions as the start
      if (bordered) *bordered = false;
      continue;
    }
    // Kabsch of the border: T0 -> current.
    Eigen::RowVector3d cp = Eigen::RowVector3d::Zero(), cx = Eigen::RowVector3d::Zero();
    for (int b : border) cp += T0.V.row(b), cx += X.row(b);
    cp /= double(border.size());
    cx /= double(border.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int b : border) C += (X.row(b) - cx).transpose() * (T0.V.row(b) - cp);
    const Eigen::Matrix3d R = polar_rotation(C);
    for (int v : members) X.row(v) = cx + (T0.V.row(v) - cp) * R.transpose();
  }

  detail::SparseCholesky cholesky;
  factorize(cholesky, system_matrix(W, core, index, lambda), "fold repair");
  // Rotations of the core and of its border (every vertex whose term involves a core vertex).
  std::vector<char> touched;
  const std::vector<int> region = grow_rings(W, core, 1, touched);
  Eigen::MatrixXd rhs(core.size(), 3), solution;
  for (int it = 0; it < iterations; ++it) {
    for (int i : region) terms.rotation(i, X, Rot, E);
    for (std::size_t r = 0; r < core.size(); ++r) {
      const int i = core[r];
      Eigen::RowVector3d b = 2.0 * terms.rhs(i, Rot) + lambda(i) * T1.row(i);
      for (RowSparse::InnerIterator e(W, i); e; ++e)
        if (index[e.col()] < 0) b += 2.0 * e.value() * X.row(e.col());
      rhs.row(static_cast<Eigen::Index>(r)) = b;
    }
    cholesky.solve_into(rhs, solution);
    for (std::size_t r = 0; r < core.size(); ++r) X.row(core[r]) = solution.row(static_cast<Eigen::Index>(r));
  }
  core_out = core;
}

Eigen::MatrixX3d repair_region(const SurfaceMesh& T0, const RowSparse& W, const ArapTerms& terms,
                               const Eigen::MatrixX3d& X0, const Eigen::MatrixX3d& T1, const Eigen::VectorXd& lambda,
                               const std::vector<int>& folded, int rings, int iterations, std::vector<int>& core_out,
                               std::vector<Eigen::Matrix3d>& Rot, Eigen::VectorXd& E) {
  Eigen::MatrixX3d X = X0;
  repair_region_in_place(T0, W, terms, X, T1, lambda, folded, rings, iterations, core_out, Rot, E);
  return X;
}

// The faces with a corner in `vertices`, sorted, each once.
std::vector<int> faces_at(const std::vector<std::vector<int>>& vertex_faces, const std::vector<int>& vertices) {
  std::vector<int> faces;
  for (int v : vertices) faces.insert(faces.end(), vertex_faces[v].begin(), vertex_faces[v].end());
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

// The inverted-face test (folds.h) is local: a face's verdict depends on the
// positions of the vertices of the faces around it. So the faces whose
// verdict a move of `moved` can change (a vertex within one ring of it) are
// judged locally (inverted_among), for the old and the new positions (the
// final count is the whole mesh's).
struct LocalFolds {
  std::vector<int> faces;          // the faces whose verdict may change
  std::vector<int> before, after;  // those inverted, with the old and the new positions
};

LocalFolds local_folds(const SurfaceMesh& T0, const std::vector<std::vector<int>>& vertex_faces,
                       const std::vector<int>& moved, const Eigen::MatrixX3d& X_old, const Eigen::MatrixX3d& X_new) {
  // By faces, not W: W lacks the pairs whose cotangent weight is 0.
  LocalFolds out;
  out.faces = faces_at(vertex_faces, face_vertices(T0, faces_at(vertex_faces, moved)));
  const std::vector<char> before = inverted_among(T0, out.faces, X_old, &vertex_faces),
                          after = inverted_among(T0, out.faces, X_new, &vertex_faces);
  for (std::size_t i = 0; i < out.faces.size(); ++i) {
    if (before[i]) out.before.push_back(out.faces[i]);
    if (after[i]) out.after.push_back(out.faces[i]);
  }
  return out;
}

// The faces around each vertex (degrees counted first: one allocation each).
std::vector<std::vector<int>> faces_around(const SurfaceMesh& mesh) {
  std::vector<int> degree(static_cast<std::size_t>(mesh.num_vertices()), 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int v : mesh.face(f)) ++degree[static_cast<std::size_t>(v)];
  std::vector<std::vector<int>> out(static_cast<std::size_t>(mesh.num_vertices()));
  for (std::size_t v = 0; v < out.size(); ++v) out[v].reserve(static_cast<std::size_t>(degree[v]));
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int v : mesh.face(f)) out[static_cast<std::size_t>(v)].push_back(f);
  return out;
}

// The clusters of the faces in bad: the connected pieces (through the
// weights) of their corners grown by `rings`, each with its faces.
std::vector<std::vector<int>> clusters_of(const SurfaceMesh& T0, const RowSparse& W, const std::vector<int>& bad,
                                          int rings) {
  const int nv = T0.num_vertices();
  std::vector<char> in_core;
  const std::vector<int> core_all = grow_rings(W, face_vertices(T0, bad), rings, in_core);
  std::vector<int> piece(nv, -1);
  int pieces = 0;
  for (int s0 : core_all) {
    if (piece[s0] >= 0) continue;
    std::vector<int> stack{s0};
    piece[s0] = pieces;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (RowSparse::InnerIterator it(W, v); it; ++it)
        if (in_core[it.col()] && piece[it.col()] < 0) piece[it.col()] = pieces, stack.push_back(static_cast<int>(it.col()));
    }
    ++pieces;
  }
  std::vector<std::vector<int>> clusters(pieces);
  for (int f : bad) clusters[piece[T0.face(f)[0]]].push_back(f);
  return clusters;
}

}  // namespace

double refinement_energy(const SurfaceMesh& T0, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, double weight,
                         const LaplacianOptions& laplacian) {
  const int nv = T0.num_vertices();
  if (X.rows() != nv || T1.rows() != nv)
    throw Error(ErrorKind::Mismatch, "refinement_energy: positions do not have one row per vertex of T0 (" +
                                         std::to_string(nv) + ")");
  const RowSparse W = arap_weights(T0, laplacian);
  const ArapTerms terms(W, T0.V);
  std::vector<Eigen::Matrix3d> R(nv);
  Eigen::VectorXd E(nv);
  for (int i = 0; i < nv; ++i) terms.rotation(i, X, R, E);
  return sum_in_order(E) + pull_energy(pull_weights(T0, weight), X, T1);
}

struct ShapeRefiner::Impl {
  const SurfaceMesh& T0;
  RefineOptions options;
  RowSparse W;                       // the ARAP weights w_ij
  std::unique_ptr<ArapTerms> terms;  // refers to W and T0.V
  Eigen::VectorXd lambda;            // the pull weights
  detail::SparseCholesky cholesky;   // 2 K + Lambda
  double seconds_factorize = 0;
  // solve_into's workspace, reused by every iteration and call.
  mutable Eigen::MatrixXd rhs, solution;
  // T0's faces around each vertex and its face areas for the area band:
  // made by the first refine() whose repairs need them, kept for the next.
  mutable std::vector<std::vector<int>> vertex_faces;
  mutable std::unique_ptr<AreaBand> band;

  Impl(const SurfaceMesh& T0_, const RefineOptions& options_) : T0(T0_), options(options_) {}
};

ShapeRefiner::~ShapeRefiner() = default;

const RefineOptions& ShapeRefiner::options() const { return impl_->options; }

ShapeRefiner::ShapeRefiner(const SurfaceMesh& T0, const RefineOptions& options, Progress* progress)
    : impl_(std::make_unique<Impl>(T0, options)) {
  if (!(options.weight > 0) || !std::isfinite(options.weight))
    throw Error(ErrorKind::InvalidArgument,
                "refine_shape: weight must be positive, got " + std::to_string(options.weight));
  if (options.max_iterations < 0 || options.repair_max_rings < 0 || options.repair_iterations < 0)
    throw Error(ErrorKind::InvalidArgument, "refine_shape: iteration and ring counts must be >= 0");
  report(progress, kStage, 0.0);
  Impl& m = *impl_;
  const int nv = T0.num_vertices();
  const auto t0 = Clock::now();
  m.W = arap_weights(T0, options.laplacian);
  m.terms = std::make_unique<ArapTerms>(m.W, T0.V);
  m.lambda = pull_weights(T0, options.weight);
  std::vector<int> all(nv), identity(nv);
  std::iota(all.begin(), all.end(), 0);
  identity = all;
  factorize(m.cholesky, system_matrix(m.W, all, identity, m.lambda), "global step");
  m.seconds_factorize = seconds_since(t0);
}

RefineResult refine_shape(const SurfaceMesh& T0, const Eigen::MatrixX3d& T1, const RefineOptions& options,
                          Progress* progress, int T1_inverted) {
  if (T1.rows() != T0.num_vertices())
    throw Error(ErrorKind::Mismatch, "refine_shape: T1 has " + std::to_string(T1.rows()) + " vertices, T0 has " +
                                         std::to_string(T0.num_vertices()));
  return ShapeRefiner(T0, options, progress).refine(T1, {}, progress, T1_inverted);
}

RefineResult ShapeRefiner::refine(const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& warm_start,
                                  Progress* progress, int T1_inverted) const {
  const Impl& m = *impl_;
  const SurfaceMesh& T0 = m.T0;
  const RefineOptions& options = m.options;
  const RowSparse& W = m.W;
  const ArapTerms& terms = *m.terms;
  const Eigen::VectorXd& lambda = m.lambda;
  const detail::SparseCholesky& cholesky = m.cholesky;
  const int nv = T0.num_vertices();
  if (T1.rows() != nv)
    throw Error(ErrorKind::Mismatch,
                "refine_shape: T1 has " + std::to_string(T1.rows()) + " vertices, T0 has " + std::to_string(nv));
  if (warm_start.size() != 0 && warm_start.rows() != nv)
    throw Error(ErrorKind::Mismatch, "refine_shape: the warm start has " + std::to_string(warm_start.rows()) +
                                         " vertices, T0 has " + std::to_string(nv));
  report(progress, kStage, 0.0);
  RefineResult res;
  res.seconds_factorize = m.seconds_factorize;

  auto t0 = Clock::now();
  std::vector<Eigen::Matrix3d> R(nv);
  Eigen::VectorXd E(nv);
  Eigen::MatrixX3d X = T1;
  RowPositions X_rows;
  auto local_step = [&]() {
    X_rows = X;
    parallel_rows(nv, [&](int i) { terms.rotation(i, X_rows, R, E); });
    return sum_in_order(E) + pull_energy(lambda, X, T1);
  };
  double energy = local_step();
  res.energy.push_back(energy);
  if (warm_start.size() != 0) {
    const Eigen::MatrixX3d X1 = std::move(X);
    X = warm_start;
    const double energy_warm = local_step();
    if (energy_warm < energy) {
      energy = energy_warm;
      res.warm_started = true;
    } else {  // back to x1 and its rotations
      X = X1;
      local_step();
    }
  }
  const Eigen::MatrixXd pull = lambda.asDiagonal() * T1;
  Eigen::MatrixXd& rhs = m.rhs;
  Eigen::MatrixXd& solution = m.solution;
  rhs.resize(nv, 3);
  for (int it = 0; it < options.max_iterations; ++it) {
    check_cancelled(progress, kStage);
    parallel_rows(nv, [&](int i) { rhs.row(i) = 2.0 * terms.rhs(i, R) + pull.row(i); });
    cholesky.solve_into(rhs, solution);
    const Eigen::MatrixX3d X_prev = X;
    X = solution;
    const double energy_new = local_step();
    res.iterations = it + 1;
    if (!(energy_new <= energy)) {  // round-off level: keep the better point
      X = X_prev;
      parallel_rows(nv, [&](int i) { terms.rotation(i, X, R, E); });
      res.converged = true;
      break;
    }
    const double change = (energy - energy_new) / std::max(energy, 1e-300);
    energy = energy_new;
    res.energy.push_back(energy);
    report(progress, kStage, 0.8 * (it + 1) / std::max(options.max_iterations, 1));
    if (change < options.relative_tolerance) {
      res.converged = true;
      break;
    }
  }
  res.seconds_solve = seconds_since(t0);

  t0 = Clock::now();
  res.inverted_before = T1_inverted >= 0 ? T1_inverted : static_cast<int>(inverted_faces(T0, T1).size());
  std::vector<int> folded = inverted_faces(T0, X);
  res.inverted_after_arap = static_cast<int>(folded.size());
  std::vector<std::vector<int>>& vertex_faces = m.vertex_faces;
  if (options.repair_folds && !folded.empty()) {
    int rings = 1;
    // Each attempt either lowers the count (and the same ring size is tried on
    // what remains) or grows the ring; at most twice the ring count in all.
    if (vertex_faces.empty()) vertex_faces = faces_around(T0);
    // Each attempt repairs every cluster of folded faces (the connected
    // pieces of their `rings`-ring neighbourhood) on its own and keeps the
    // clusters whose count drops; when none does, the ring grows. At most
    // twice the ring count of attempts.
    for (int attempt = 0; !folded.empty() && rings <= options.repair_max_rings &&
                          attempt < 2 * options.repair_max_rings;
         ++attempt) {
      check_cancelled(progress, kStage);
      const std::vector<std::vector<int>> clusters = clusters_of(T0, W, folded, rings);
      bool improved = false;
      for (const std::vector<int>& cluster : clusters) {
        if (cluster.empty()) continue;
        std::vector<int> core;
        Eigen::MatrixX3d candidate =
            repair_region(T0, W, terms, X, T1, lambda, cluster, rings, options.repair_iterations, core, R, E);
        const LocalFolds local = local_folds(T0, vertex_faces, core, X, candidate);
        if (local.after.size() >= local.before.size()) continue;
        X = std::move(candidate);
        // folded := (folded minus the judged faces) plus those judged inverted now.
        std::vector<int> next;
        std::set_difference(folded.begin(), folded.end(), local.faces.begin(), local.faces.end(),
                            std::back_inserter(next));
        next.insert(next.end(), local.after.begin(), local.after.end());
        std::sort(next.begin(), next.end());
        folded = std::move(next);
        ++res.repaired_regions;
        improved = true;
      }
      if (!improved) ++rings;  // nothing better: a larger neighbourhood next
    }
  }
  if (options.area_band > 0 && options.area_max_rings > 0) {
    // The area repair: the faces whose log2 area change is out of
    // +-area_band, cluster by cluster as the fold repair, for 1, 2, 4, ...
    // rings up to area_max_rings, one pass each. A cluster's region is kept
    // when the faces with a corner in it cost less (AreaBand::cost: 1 per
    // face out of the band plus its distance) and the faces within a ring of
    // it have no more folds; a region that holds a whole component is left.
    if (vertex_faces.empty()) vertex_faces = faces_around(T0);
    if (!m.band) m.band = std::make_unique<AreaBand>(T0, options.area_band);
    const AreaBand& band = *m.band;
    std::vector<int> outside;
    for (int f = 0; f < T0.num_faces(); ++f)
      if (band.excess(X, f) > 0) outside.push_back(f);
    res.outside_band_before = static_cast<int>(outside.size());
    auto faces_of = [&](const std::vector<int>& vertices) { return faces_at(vertex_faces, vertices); };
    // sorted := (sorted minus `judged`) plus those of `judged` that keep(f).
    auto update = [](std::vector<int>& sorted, const std::vector<int>& judged, auto keep) {
      std::vector<int> next;
      std::set_difference(sorted.begin(), sorted.end(), judged.begin(), judged.end(), std::back_inserter(next));
      for (std::size_t k = 0; k < judged.size(); ++k)
        if (keep(k)) next.push_back(judged[k]);
      std::sort(next.begin(), next.end());
      sorted = std::move(next);
    };
    // A candidate: the repair of one cluster from the pass's positions X,
    // its core rows, the faces it moves and judges, and its verdicts.
    struct Candidate {
      std::vector<int> core, moved, judged, influence;  // influence: the vertices the verdicts read
      Eigen::MatrixX3d positions;                       // the core's rows
      std::vector<char> before, after;                  // judged faces folded without / with the repair
      bool bordered = true, better = false;
    };
    struct Workspace {
      Eigen::MatrixX3d X;  // == X outside an evaluation
      std::vector<Eigen::Matrix3d> R;
      Eigen::VectorXd E;
      int pass = -1;
    };
    auto evaluate = [&](const std::vector<int>& cluster, int rings, Workspace& ws) {
      Candidate c;
      repair_region_in_place(T0, W, terms, ws.X, T1, lambda, cluster, rings, options.repair_iterations, c.core, ws.R,
                             ws.E, &c.bordered);
      c.positions.resize(static_cast<Eigen::Index>(c.core.size()), 3);
      for (std::size_t r = 0; r < c.core.size(); ++r) c.positions.row(static_cast<Eigen::Index>(r)) = ws.X.row(c.core[r]);
      if (c.bordered) {
        // Rings by faces (W lacks the pairs whose cotangent weight is 0):
        // moved, the faces with a corner in the core; judged, those whose
        // fold verdict reads a core vertex; influence, what the verdicts read.
        c.moved = faces_of(c.core);
        c.judged = faces_of(face_vertices(T0, c.moved));
        c.influence = face_vertices(T0, faces_of(face_vertices(T0, c.judged)));
        // The areas first (cheap; most candidates stop here), then the folds.
        c.better = band.cost(ws.X, c.moved) < band.cost(X, c.moved);
        if (c.better) {
          c.before = inverted_among(T0, c.judged, X, &vertex_faces);
          c.after = inverted_among(T0, c.judged, ws.X, &vertex_faces);
        }
      }
      for (int v : c.core) ws.X.row(v) = X.row(v);
      return c;
    };
    const std::size_t max_cluster = std::max<std::size_t>(1, static_cast<std::size_t>(0.02 * T0.num_faces()));
    tbb::enumerable_thread_specific<Workspace> workspaces;
    Workspace serial;
    std::vector<char> changed(static_cast<std::size_t>(nv), 0);
    int pass = 0;
    const int max_rings = options.area_max_rings;
    for (int rings = 1; !outside.empty() && rings <= max_rings;  // 1, 2, 4, ..., max_rings
         rings = rings < max_rings ? std::min(2 * rings, max_rings) : max_rings + 1, ++pass) {
      check_cancelled(progress, kStage);
      std::vector<std::vector<int>> clusters = clusters_of(T0, W, outside, rings);
      // A cluster of more than 2 % of the faces is a part whose area changed
      // as a whole (a swollen body under another source's scale), not a
      // local defect: left (re-placing it by T0 would undo the transfer).
      for (std::vector<int>& cluster : clusters)
        if (cluster.size() > max_cluster) cluster.clear();
      // Every cluster's candidate from the same X, in parallel; then kept in
      // order. A candidate reads X within 2 rings of its core and its
      // verdicts within 3; one whose 3 rings hold a vertex that an earlier
      // one of the pass moved is made again from the positions then, so the
      // result is that of one cluster after the other, on any thread count.
      std::vector<Candidate> candidates(clusters.size());
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, clusters.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          Workspace& ws = workspaces.local();
                          if (ws.pass != pass) {
                            ws.X = X;
                            ws.R.resize(static_cast<std::size_t>(nv));
                            ws.E.resize(nv);
                            ws.pass = pass;
                          }
                          // Isolated: while a nested parallel loop (the fold
                          // test, a solve) waits, this thread must not take
                          // another cluster into the same workspace.
                          for (std::size_t k = range.begin(); k != range.end(); ++k)
                            if (!clusters[k].empty())
                              tbb::this_task_arena::isolate([&] { candidates[k] = evaluate(clusters[k], rings, ws); });
                        });
      std::vector<int> moved_now;
      for (std::size_t k = 0; k < clusters.size(); ++k) {
        Candidate& c = candidates[k];
        if (clusters[k].empty() || !c.bordered) continue;
        if (std::any_of(c.influence.begin(), c.influence.end(), [&](int v) { return changed[v] != 0; })) {
          serial.X = X;
          serial.R.resize(static_cast<std::size_t>(nv));
          serial.E.resize(nv);
          c = evaluate(clusters[k], rings, serial);
        }
        if (!c.bordered || !c.better) continue;
        if (std::count(c.after.begin(), c.after.end(), 1) > std::count(c.before.begin(), c.before.end(), 1)) continue;
        for (std::size_t r = 0; r < c.core.size(); ++r) {
          X.row(c.core[r]) = c.positions.row(static_cast<Eigen::Index>(r));
          changed[c.core[r]] = 1;
          moved_now.push_back(c.core[r]);
        }
        // folded there: the local verdicts, and the faces counted only as
        // part of a closed component turned inside out (a local move that
        // folds none does not turn a component over).
        update(folded, c.judged, [&](std::size_t i) {
          return c.after[i] != 0 ||
                 (c.before[i] == 0 && std::binary_search(folded.begin(), folded.end(), c.judged[i]));
        });
        update(outside, c.moved, [&](std::size_t i) { return band.excess(X, c.moved[i]) > 0; });
        ++res.area_repaired_regions;
      }
      for (int v : moved_now) changed[v] = 0;
    }
    res.outside_band_after = static_cast<int>(outside.size());
  }
  // The whole mesh's verdict after the fold repair (it judged its clusters
  // locally; the area repair keeps `folded` up to date itself).
  if (res.repaired_regions > 0) folded = inverted_faces(T0, X);
  res.inverted_after = static_cast<int>(folded.size());
  if (res.inverted_after > 0)
    res.repair_note = !options.repair_folds
                          ? "fold repair is off (refine.repair)"
                          : std::to_string(res.inverted_after) + " faces stay inverted: re-placing their " +
                                std::to_string(options.repair_max_rings) +
                                "-ring neighbourhood by T0's and relaxing it did not lower the count (the "
                                "transfer folds a larger region there; refine.repair_rings)";
  res.seconds_repair = seconds_since(t0);
  res.X = std::move(X);
  report(progress, kStage, 1.0);
  return res;
}

}  // namespace cagex
