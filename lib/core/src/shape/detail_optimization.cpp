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

// The options' checks of the constructor and set_options.
void check_options(const DetailOptions& options) {
  if (!(options.omega > 0) || !std::isfinite(options.omega))
    throw Error(ErrorKind::InvalidArgument,
                "optimize_detail: omega must be positive, got " + std::to_string(options.omega));
  if (options.max_iterations < 0)
    throw Error(ErrorKind::InvalidArgument, "optimize_detail: max_iterations must be >= 0");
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

struct DetailOptimizer::Impl {
  const SurfaceMesh& T0;
  DetailOptions options;
  double w2 = 0.0;
  RowSparse L_rows, Lt_rows;
  Eigen::SparseMatrix<double> Lt;  // kept for set_options' refactorisation
  detail::SparseCholesky cholesky;
  Eigen::VectorXd r, sign;
  Eigen::MatrixX3d N0;
  double seconds_factorize = 0.0;
  // solve_into's workspace, reused by every iteration and call.
  mutable Eigen::MatrixXd rhs, solution;

  Impl(const SurfaceMesh& T0_, const DetailOptions& options_) : T0(T0_), options(options_) {}
};

DetailOptimizer::~DetailOptimizer() = default;

DetailOptimizer::DetailOptimizer(const SurfaceMesh& T0, const DetailOptions& options, Progress* progress)
    : impl_(std::make_unique<Impl>(T0, options)) {
  const int nv = T0.num_vertices();
  check_options(options);
  report(progress, "detail optimisation", 0.0);
  Impl& m = *impl_;
  m.w2 = options.omega * options.omega;
  const auto t0 = Clock::now();
  const Eigen::SparseMatrix<double> L = row_normalized_laplacian(T0, options.laplacian);
  Eigen::SparseMatrix<double> Lt = L.transpose();
  m.L_rows = L;  // for the parallel products of the iterations
  m.Lt_rows = Lt;
  m.Lt = Lt;
  // L^T L + omega^2 I, factorised from L^T without forming the product.
  if (!m.cholesky.factorize_normal(m.Lt, m.w2))
    throw Error(ErrorKind::NumericalFailure,
                "optimize_detail: factorisation of L^T L + omega^2 I failed (" +
                    std::to_string(nv) + " vertices)");
  m.seconds_factorize = seconds_since(t0);

  // Detail magnitudes r_v and the convex/concave sign s_v on T0.
  const Eigen::MatrixX3d L0 = L * T0.V;
  m.r = row_norms(L0);
  m.N0 = vertex_normals(T0, T0.V);
  m.sign.resize(nv);
  for (int v = 0; v < nv; ++v) {
    const double along = L0.row(v).dot(m.N0.row(v));
    // Only a clear sign counts (|cos| > 0.5); otherwise no flip test.
    m.sign(v) = along > 0.5 * m.r(v) ? 1.0 : (along < -0.5 * m.r(v) ? -1.0 : 0.0);
  }
}

const DetailOptions& DetailOptimizer::options() const { return impl_->options; }

bool DetailOptimizer::reusable(const DetailOptions& a, const DetailOptions& b) {
  return a.laplacian.clamp_fraction == b.laplacian.clamp_fraction;
}

void DetailOptimizer::set_options(const DetailOptions& options) {
  Impl& m = *impl_;
  if (!reusable(m.options, options))
    throw Error(ErrorKind::InvalidArgument, "optimize_detail: another Laplacian needs a new optimiser");
  check_options(options);
  if (options.omega != m.options.omega) {
    const auto t0 = Clock::now();
    const double w2 = options.omega * options.omega;
    if (!m.cholesky.refactorize_normal(m.Lt, w2)) {
      // Put the old factorisation back (it succeeded before).
      m.cholesky.refactorize_normal(m.Lt, m.w2);
      throw Error(ErrorKind::NumericalFailure,
                  "optimize_detail: factorisation of L^T L + omega^2 I failed (" +
                      std::to_string(m.T0.num_vertices()) + " vertices)");
    }
    m.w2 = w2;
    m.seconds_factorize = seconds_since(t0);
  }
  m.options = options;
}

Eigen::VectorXd DetailOptimizer::detail_loss(const Eigen::MatrixX3d& X) const {
  const Impl& m = *impl_;
  if (X.rows() != m.T0.num_vertices())
    throw Error(ErrorKind::Mismatch, "detail_loss: positions have " + std::to_string(X.rows()) +
                                         " rows, T0 has " + std::to_string(m.T0.num_vertices()) +
                                         " vertices");
  Eigen::MatrixX3d LX;
  multiply(m.L_rows, X, LX);
  return (row_norms(LX) - m.r).cwiseAbs();
}

DetailResult optimize_detail(const SurfaceMesh& T0, const Eigen::MatrixX3d& T1,
                             const DetailOptions& options, Progress* progress) {
  if (T1.rows() != T0.num_vertices())
    throw Error(ErrorKind::Mismatch, "optimize_detail: T1 has " + std::to_string(T1.rows()) +
                                         " vertices, T0 has " + std::to_string(T0.num_vertices()));
  return DetailOptimizer(T0, options, progress).optimize(T1, {}, progress);
}

DetailResult DetailOptimizer::optimize(const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& warm_start,
                                       Progress* progress) const {
  const Impl& m = *impl_;
  const SurfaceMesh& T0 = m.T0;
  const DetailOptions& options = m.options;
  const int nv = T0.num_vertices();
  if (T1.rows() != nv)
    throw Error(ErrorKind::Mismatch, "optimize_detail: T1 has " + std::to_string(T1.rows()) +
                                         " vertices, T0 has " + std::to_string(nv));
  if (warm_start.size() != 0 && warm_start.rows() != nv)
    throw Error(ErrorKind::Mismatch, "optimize_detail: the warm start has " + std::to_string(warm_start.rows()) +
                                         " vertices, T0 has " + std::to_string(nv));
  const std::string stage = "detail optimisation";
  report(progress, stage, 0.0);
  DetailResult result;
  result.seconds_factorize = m.seconds_factorize;
  const double w2 = m.w2;
  const RowSparse& L_rows = m.L_rows;
  const RowSparse& Lt_rows = m.Lt_rows;
  const detail::SparseCholesky& cholesky = m.cholesky;
  const Eigen::VectorXd& r = m.r;
  const Eigen::VectorXd& sign = m.sign;
  const Eigen::MatrixX3d& N0 = m.N0;
  Eigen::MatrixXd& rhs = m.rhs;
  Eigen::MatrixXd& solution = m.solution;
  const auto t0 = Clock::now();
  const Eigen::MatrixX3d w2X1 = w2 * T1;

  Eigen::MatrixX3d X = T1;
  Eigen::MatrixX3d LX;
  multiply(L_rows, X, LX);
  double energy = detail_energy(LX, r, X, T1, options.omega);
  result.energy.push_back(energy);
  Eigen::VectorXd before = (row_norms(LX) - r).cwiseAbs();
  summarize(before, result.detail_loss_mean_before, result.detail_loss_max_before);
  if (warm_start.size() != 0) {
    Eigen::MatrixX3d LW;
    multiply(L_rows, warm_start, LW);
    const double energy_warm = detail_energy(LW, r, warm_start, T1, options.omega);
    if (energy_warm < energy) {
      X = warm_start;
      LX = std::move(LW);
      energy = energy_warm;
    }
  }

  Eigen::MatrixX3d D(nv, 3);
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
