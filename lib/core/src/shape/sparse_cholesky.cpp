#include "sparse_cholesky.h"

#include <Eigen/SparseCholesky>
#include <cstdlib>
#include <cstring>
#include <mutex>

#ifdef CAGEX_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#include <tbb/parallel_invoke.h>
#endif

namespace cagex::detail {

#ifdef CAGEX_HAVE_CHOLMOD
namespace {
// Eigen's CHOLMOD wrapper plus cholmod_solve2 with its dense workspace kept
// between calls: the plain solve allocates (and the kernel zero-fills) a few
// n by k blocks per call, which for the geodesic preconditioner (n = 127k,
// k = 8, one solve per CG iteration) showed as page faults in the profile.
// Large multi-column solves with a simplicial factor are split in two column
// halves solved at once on two threads, each with its own cholmod_common and
// workspace (the factor is only read by a solve).
//
// BLAS: CHOLMOD's supernodal factorisation and solves call BLAS/LAPACK (the
// only system-BLAS users in the project); Debian's serial OpenBLAS is not
// safe for concurrent calls, so those are serialised by blas_mutex().
// Simplicial factorisations and solves use no BLAS and run concurrently.
std::mutex& blas_mutex() {
  static std::mutex mutex;
  return mutex;
}

class CholmodKeepingWorkspace
    : public Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  CholmodKeepingWorkspace() { cholmod_start(&second_common_); }
  CholmodKeepingWorkspace(const CholmodKeepingWorkspace&) = delete;
  CholmodKeepingWorkspace& operator=(const CholmodKeepingWorkspace&) = delete;
  ~CholmodKeepingWorkspace() {
    for (Workspace* w : {&first_, &second_})
      for (cholmod_dense** d : {&w->x, &w->y, &w->e})
        if (*d) cholmod_free_dense(d, w == &first_ ? &cholmod() : &second_common_);
    cholmod_finish(&second_common_);
  }

  bool supernodal() const { return m_cholmodFactor && m_cholmodFactor->is_super; }

  // A A^T + beta I from A itself (CHOLMOD's unsymmetric mode: the product is
  // never formed; the ordering is of A A^T). Solves then go through
  // solve_into (Eigen's own solve() does not know this factor).
  bool analyze_normal(const Eigen::SparseMatrix<double>& A) {
    cholmod_sparse a = Eigen::viewAsCholmod(A);
    if (m_cholmodFactor) cholmod_free_factor(&m_cholmodFactor, &cholmod());
    // AMD on the pattern of A A^T (CHOLMOD's unsymmetric default, COLAMD,
    // gave more fill: slower solves).
    cholmod().nmethods = 1;
    cholmod().method[0].ordering = CHOLMOD_AMD;
    m_cholmodFactor = cholmod_analyze(&a, &cholmod());
    return m_cholmodFactor != nullptr;
  }
  bool factorize_normal(const Eigen::SparseMatrix<double>& A, double beta) {
    if (!m_cholmodFactor) return false;
    cholmod_sparse a = Eigen::viewAsCholmod(A);
    double shift[2] = {beta, 0.0};
    std::unique_lock<std::mutex> lock(blas_mutex(), std::defer_lock);
    if (supernodal()) lock.lock();
    return cholmod_factorize_p(&a, shift, nullptr, 0, m_cholmodFactor, &cholmod()) &&
           cholmod().status == CHOLMOD_OK;
  }

  bool solve_into(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) const {
    if (!m_cholmodFactor) return false;
    cholmod_common& common = const_cast<CholmodKeepingWorkspace*>(this)->cholmod();  // workspace only
    const Eigen::Index n = B.rows(), k = B.cols();
    X.resize(n, k);
    if (supernodal()) {
      const std::lock_guard<std::mutex> lock(blas_mutex());
      return solve_columns(B, 0, k, X, first_, common);
    }
    if (k < 2 || n < 20000) return solve_columns(B, 0, k, X, first_, common);
    const Eigen::Index half = k / 2;
    bool ok_first = false, ok_second = false;
    tbb::parallel_invoke([&] { ok_first = solve_columns(B, 0, half, X, first_, common); },
                         [&] { ok_second = solve_columns(B, half, k - half, X, second_, second_common_); });
    return ok_first && ok_second;
  }

 private:
  struct Workspace {
    cholmod_dense *x = nullptr, *y = nullptr, *e = nullptr;
  };
  // Columns [c0, c0 + count) of B into the same columns of X.
  bool solve_columns(const Eigen::MatrixXd& B, Eigen::Index c0, Eigen::Index count, Eigen::MatrixXd& X,
                     Workspace& w, cholmod_common& common) const {
    cholmod_dense b{};
    b.nrow = static_cast<std::size_t>(B.rows());
    b.ncol = static_cast<std::size_t>(count);
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = const_cast<double*>(B.data() + c0 * B.rows());  // read only
    b.z = nullptr;
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, m_cholmodFactor, &b, nullptr, &w.x, nullptr, &w.y, &w.e, &common)) return false;
    X.middleCols(c0, count) = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(
        static_cast<const double*>(w.x->x), static_cast<Eigen::Index>(w.x->nrow),
        static_cast<Eigen::Index>(w.x->ncol), Eigen::OuterStride<>(static_cast<Eigen::Index>(w.x->d)));
    return true;
  }

  mutable Workspace first_, second_;
  mutable cholmod_common second_common_;
};
}  // namespace
#endif

struct SparseCholesky::Impl {
  bool use_cholmod = false;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> eigen_llt;
#ifdef CAGEX_HAVE_CHOLMOD
  CholmodKeepingWorkspace cholmod;
  bool normal = false;  // factor of factorize_normal(): solve through solve_into only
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
    std::unique_lock<std::mutex> lock(blas_mutex(), std::defer_lock);
    if (impl_->cholmod.supernodal()) lock.lock();  // known after analyze()
    impl_->cholmod.factorize(A);
    return impl_->cholmod.info() == Eigen::Success;
  }
#endif
  impl_->eigen_llt.factorize(A);
  return impl_->eigen_llt.info() == Eigen::Success;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
#ifdef CAGEX_HAVE_CHOLMOD
  if (impl_->use_cholmod) {
    if (impl_->normal) {
      Eigen::MatrixXd X;
      impl_->cholmod.solve_into(B, X);
      return X;
    }
    std::unique_lock<std::mutex> lock(blas_mutex(), std::defer_lock);
    if (impl_->cholmod.supernodal()) lock.lock();
    return impl_->cholmod.solve(B);
  }
#endif
  return impl_->eigen_llt.solve(B);
}

void SparseCholesky::solve_into(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) const {
#ifdef CAGEX_HAVE_CHOLMOD
  if (impl_->use_cholmod && impl_->cholmod.solve_into(B, X)) return;
#endif
  X = solve(B);
}

bool SparseCholesky::factorize_normal(const Eigen::SparseMatrix<double>& A, double beta) {
#ifdef CAGEX_HAVE_CHOLMOD
  if (impl_->use_cholmod) {
    impl_->normal = true;
    return impl_->cholmod.analyze_normal(A) && impl_->cholmod.factorize_normal(A, beta);
  }
#endif
  Eigen::SparseMatrix<double> K = A * A.transpose();
  Eigen::SparseMatrix<double> I(K.rows(), K.cols());
  I.setIdentity();
  K += beta * I;
  analyze(K);
  return factorize(K);
}

bool SparseCholesky::refactorize_normal(const Eigen::SparseMatrix<double>& A, double beta) {
#ifdef CAGEX_HAVE_CHOLMOD
  if (impl_->use_cholmod) {
    if (!impl_->normal) return factorize_normal(A, beta);
    return impl_->cholmod.factorize_normal(A, beta);
  }
#endif
  Eigen::SparseMatrix<double> K = A * A.transpose();
  Eigen::SparseMatrix<double> I(K.rows(), K.cols());
  I.setIdentity();
  K += beta * I;
  return factorize(K);  // the pattern of analyze() above
}

const char* SparseCholesky::backend() const { return impl_->use_cholmod ? "cholmod" : "eigen-simplicial-llt"; }

}  // namespace cagex::detail
