// Internal to cagex_detail: a sparse Cholesky factorisation of a symmetric
// positive definite matrix with the symbolic analysis done once and the
// numeric factorisation redone when the values change. CHOLMOD (SuiteSparse)
// when available, Eigen's SimplicialLLT otherwise (or when the environment
// variable CAGEX_SPARSE_SOLVER=eigen or =cholmod, for comparisons).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace cagex::detail {

class SparseCholesky {
 public:
  // prefer_cholmod: CHOLMOD when compiled in (faster on the 2-ring Laplacian
  // systems); false: Eigen's SimplicialLLT (measured faster than CHOLMOD with
  // the reference BLAS on the block-tridiagonal geodesic systems).
  // supernodal_switch: CHOLMOD's rule, supernodal when flops / nnz(L) >= this
  // (CHOLMOD's default 40; 0 keeps it).
  explicit SparseCholesky(bool prefer_cholmod = true, double supernodal_switch = 0);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // A  n by n, symmetric; only its lower triangle is read.
  void analyze(const Eigen::SparseMatrix<double>& A);
  // Same pattern as analyze(); false when A is not positive definite.
  bool factorize(const Eigen::SparseMatrix<double>& A);
  // Analyses and factorises A A^T + beta I (A n by m, any pattern) without
  // forming A A^T when CHOLMOD is used; false when not positive definite.
  bool factorize_normal(const Eigen::SparseMatrix<double>& A, double beta);
  // The numeric factorisation of A A^T + beta I again, with the analysis of
  // the last factorize_normal() (same A pattern, another beta or values).
  bool refactorize_normal(const Eigen::SparseMatrix<double>& A, double beta);
  // B  n by k right-hand sides.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  // The same into X, reusing the solver's workspace between calls (for many
  // repeated solves of the same size). Not thread-safe: one caller at a time.
  void solve_into(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) const;
  const char* backend() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cagex::detail
