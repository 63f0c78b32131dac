#include "sparse_cholesky.h"

#include <Eigen/SparseCholesky>
#include <cstdlib>
#include <cstring>

#ifdef CAGEX_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace cagex::detail {

struct SparseCholesky::Impl {
  bool use_cholmod = false;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> eigen_llt;
#ifdef CAGEX_HAVE_CHOLMOD
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod;
#endif
};

SparseCholesky::SparseCholesky(bool prefer_cholmod, double supernodal_switch) : impl_(std::make_unique<Impl>()) {
#ifdef CAGEX_HAVE_CHOLMOD
  impl_->use_cholmod = prefer_cholmod;
  if (supernodal_switch > 0) impl_->cholmod.cholmod().supernodal_switch = supernodal_switch;
  const char* choice = std::getenv("CAGEX_SPARSE_SOLVER");
  if (choice && std::strcmp(choice, "eigen") == 0) impl_->use_cholmod = false;
  if (choice && std::strcmp(choice, "cholmod") == 0) impl_->use_cholmod = true;
#else
  (void)prefer_cholmod;
  (void)supernodal_switch;
#endif
}

SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
#ifdef CAGEX_HAVE_CHOLMOD
  if (impl_->use_cholmod) {
    impl_->cholmod.analyzePattern(A);
    return;
  }
#endif
  impl_->eigen_llt.analyzePattern(A);
}

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
#ifdef CAGEX_HAVE_CHOLMOD
  if (impl_->use_cholmod) {
    impl_->cholmod.factorize(A);
    return impl_->cholmod.info() == Eigen::Success;
  }
#endif
  impl_->eigen_llt.factorize(A);
  return impl_->eigen_llt.info() == Eigen::Success;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
#ifdef CAGEX_HAVE_CHOLMOD
  if (impl_->use_cholmod) return impl_->cholmod.solve(B);
#endif
  return impl_->eigen_llt.solve(B);
}

const char* SparseCholesky::backend() const { return impl_->use_cholmod ? "cholmod" : "eigen-simplicial-llt"; }

}  // namespace cagex::detail
