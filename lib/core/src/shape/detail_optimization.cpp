// Detail-preserving optimisation, Meng et al. Eq. 5, by alternation with one
// factorisation (see detail_optimization.h).
#include "cagex/shape/detail_optimization.h"

#include <chrono>
#include <cmath>
#include <string>

#include "cagex/mesh/error.h"
#include "sparse_cholesky.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace cagex {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Eigen::VectorXd row_norms(const Eigen::MatrixX3d& M) { return M.rowwise().norm(); }

// Eq. 5: sum_v (||(L x)_v|| - r_v)^2 + omega^2 ||x - x1||^2.
double detail_energy(const Eigen::MatrixX3d& LX, const Eigen::VectorXd& r, const Eigen::MatrixX3d& X,
                     const Eigen::MatrixX3d& X1, double omega) {
  return (row_norms(LX) - r).squaredNorm() + omega * omega * (X - X1).squaredNorm();
}

// out = A X for a row-major sparse A, rows in parallel (TBB).
using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
void multiply(const RowSparse& A, const Eigen::MatrixX3d& X, Eigen::MatrixX3d& out) {
  out.resize(A.rows(), 3);
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(A.rows()), 4096), [&](const tbb::blocked_range<int>& rows) {
    for (int i = rows.begin(); i != rows.end(); ++i) {
      Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
      for (RowSparse::InnerIterator it(A, i); it; ++it) sum += it.value() * X.row(it.col());
      out.row(i) = sum;
    }
  });
}

void summarize(const Eigen::VectorXd& loss, double& mean, double& max) {
  mean = loss.size() ? loss.mean() : 0.0;
  max = loss.size() ? loss.maxCoeff() : 0.0;
}

}  // namespace

Eigen::VectorXd detail_loss(const SurfaceMesh& T0, const Eigen::MatrixX3d& X,
                            const LaplacianOptions& options) {
  if (X.rows() != T0.num_vertices())
    throw Error(ErrorKind::Mismatch, "detail_loss: positions have " + std::to_string(X.rows()) +
                                         " rows, T0 has " + std::to_string(T0.num_vertices()) +
                                         " vertices");
  const Eigen::SparseMatrix<double> L = row_normalized_laplacian(T0, options);
  const Eigen::MatrixX3d LX = L * X, L0 = L * T0.V;
  return (row_norms(LX) - row_norms(L0)).cwiseAbs();
}

DetailResult optimize_detail(const SurfaceMesh& T0, const Eigen::MatrixX3d& T1,
                             const DetailOptions& options, Progress* progress) {
  const int nv = T0.num_vertices();
  if (T1.rows() != nv)
    throw Error(ErrorKind::Mismatch, "optimize_detail: T1 has " + std::to_string(T1.rows()) +
                                         " vertices, T0 has " + std::to_string(nv));
  if (!(options.omega > 0) || !std::isfinite(options.omega))
    throw Error(ErrorKind::InvalidArgument,
                "optimize_detail: omega must be positive, got " + std::to_string(options.omega));
  if (options.max_iterations < 0)
    throw Error(ErrorKind::InvalidArgument, "optimize_detail: max_iterations must be >= 0");
  const std::string stage = "detail optimisation";
  report(progress, stage, 0.0);
  DetailResult result;
  const double w2 = options.omega * options.omega;

  auto t0 = Clock::now();
  const Eigen::SparseMatrix<double> L = row_normalized_laplacian(T0, options.laplacian);
  const Eigen::SparseMatrix<double> Lt = L.transpose();
  const RowSparse L_rows = L, Lt_rows = Lt;  // for the parallel products of the iterations
  // L^T L + omega^2 I, factorised from L^T without forming the product.
  detail::SparseCholesky cholesky;
  if (!cholesky.factorize_normal(Lt, w2))
    throw Error(ErrorKind::NumericalFailure,
                "optimize_detail: factorisation of L^T L + omega^2 I failed (" +
                    std::to_string(nv) + " vertices)");
  result.seconds_factorize = seconds_since(t0);

  t0 = Clock::now();
  // Detail magnitudes r_v and the convex/concave sign s_v on T0.
  const Eigen::MatrixX3d L0 = L * T0.V;
  const Eigen::VectorXd r = row_norms(L0);
  const Eigen::MatrixX3d N0 = vertex_normals(T0, T0.V);
  Eigen::VectorXd sign(nv);
  for (int v = 0; v < nv; ++v) {
    const double along = L0.row(v).dot(N0.row(v));
    // Only a clear sign counts (|cos| > 0.5); otherwise no flip test.
    sign(v) = along > 0.5 * r(v) ? 1.0 : (along < -0.5 * r(v) ? -1.0 : 0.0);
  }
  const Eigen::MatrixX3d w2X1 = w2 * T1;

  Eigen::MatrixX3d X = T1;
  Eigen::MatrixX3d LX = L * X;
  double energy = detail_energy(LX, r, X, T1, options.omega);
  result.energy.push_back(energy);
  Eigen::VectorXd before = (row_norms(LX) - r).cwiseAbs();
  summarize(before, result.detail_loss_mean_before, result.detail_loss_max_before);

  Eigen::MatrixX3d D(nv, 3);
  Eigen::MatrixXd rhs, solution;  // kept between iterations (solve_into reuses the workspace)
  Eigen::MatrixX3d LtD;
  double extrapolation = 1.0;
  for (int it = 0; it < options.max_iterations; ++it) {
    check_cancelled(progress, stage);
    // d-step: the minimiser d_v = r_v (Lx)_v / ||(Lx)_v|| (optionally with the
    // normal fallback where (Lx)_v is tiny or flipped).
    auto needs_fallback = [&](int v) {
      const double len = LX.row(v).norm();
      const bool tiny = !(len > options.tiny_fraction * r(v)) || len == 0.0;
      const bool flipped = sign(v) != 0.0 && LX.row(v).dot(N0.row(v)) * sign(v) < 0.0;
      return tiny || (options.flip_fallback && flipped);
    };
    auto build_targets = [&](bool fallback) {
      // The current normals only when some vertex needs them.
      bool any = false;
      for (int v = 0; fallback && v < nv && !any; ++v) any = needs_fallback(v);
      const Eigen::MatrixX3d N = any ? vertex_normals(T0, X) : Eigen::MatrixX3d();
      for (int v = 0; v < nv; ++v) {
        const double len = LX.row(v).norm();
        if (any && needs_fallback(v) && N.row(v).squaredNorm() > 0) {
          const double s = sign(v) != 0.0 ? sign(v) : 1.0;
          D.row(v) = r(v) * s * N.row(v);
        } else if (len > 0) {
          D.row(v) = (r(v) / len) * LX.row(v);
        } else {
          D.row(v).setZero();  // r_v must be 0 too, or any direction is as good
        }
      }
    };
    auto x_step = [&]() -> Eigen::MatrixX3d {
      multiply(Lt_rows, D, LtD);
      rhs = LtD + w2X1;
      cholesky.solve_into(rhs, solution);
      return solution;
    };
    build_targets(true);
    Eigen::MatrixX3d X_new = x_step();
    Eigen::MatrixX3d LX_new;
    multiply(L_rows, X_new, LX_new);
    double energy_new = detail_energy(LX_new, r, X_new, T1, options.omega);
    if (energy_new > energy) {
      // The fallback targets are not the exact minimiser: redo the step with
      // the exact d, for which E(x_new) <= E(x_new, d) <= E(x, d) = E(x).
      build_targets(false);
      X_new = x_step();
      multiply(L_rows, X_new, LX_new);
      energy_new = detail_energy(LX_new, r, X_new, T1, options.omega);
    }
    if (!(energy_new <= energy)) {  // round-off level: stop at the better point
      result.converged = true;
      break;
    }
    if (options.extrapolation && it > 0) {
      // Safeguarded extrapolation along the last step (the alternation
      // converges linearly, with steps that keep their direction): taken
      // only when it lowers the exact energy, so monotonicity is kept.
      const Eigen::MatrixX3d X_try = X_new + extrapolation * (X_new - X);
      Eigen::MatrixX3d LX_try;
      multiply(L_rows, X_try, LX_try);
      const double energy_try = detail_energy(LX_try, r, X_try, T1, options.omega);
      if (energy_try < energy_new) {
        X_new = X_try;
        LX_new = LX_try;
        energy_new = energy_try;
        extrapolation = std::min(2.0 * extrapolation, 8.0);
      } else {
        extrapolation = std::max(0.5 * extrapolation, 0.25);
      }
    }
    const double change = (energy - energy_new) / std::max(energy, 1e-300);
    X = std::move(X_new);
    LX = std::move(LX_new);
    energy = energy_new;
    result.energy.push_back(energy);
    result.iterations = it + 1;
    report(progress, stage, double(it + 1) / options.max_iterations);
    if (change < options.relative_tolerance) {
      result.converged = true;
      break;
    }
  }
  result.seconds_solve = seconds_since(t0);
  const Eigen::VectorXd after = (row_norms(LX) - r).cwiseAbs();
  summarize(after, result.detail_loss_mean_after, result.detail_loss_max_after);
  result.X = std::move(X);
  report(progress, stage, 1.0);
  return result;
}

}  // namespace cagex
