// The shape-space geodesic of Kilian, Mitra, Pottmann 2007 (see
// cagex/shape/interpolation.h): inexact Gauss-Newton on the path energy with a
// rotated, time-coupled preconditioner.
#include "interpolation_internal.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <unsupported/Eigen/FFT>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <vector>

#include "cagex/mesh/error.h"
#include "cagex/mesh/rotation.h"
#include "cagex/shape/laplacian.h"
#include "sparse_cholesky.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace cagex::interpolation_internal {

// ---- shape-space geodesic ----------------------------------------------------

constexpr const char* kStage = "interpolation (geodesic)";

// Per step i (frames i -> i+1) and edge (a, b), with ea = p^i_a - p^i_b and
// eb = p^i+1_a - p^i+1_b, the residuals of the path energy, weighted by
// sqrt(w_e), and their gradients with respect to ea and eb.
//   Midpoint   r = sqrt(2) <(ea + eb) / 2, eb - ea> = (|eb|^2 - |ea|^2) / sqrt(2).
//   Endpoints  r0 = <ea, eb - ea> (metric at P_i), r1 = <eb, eb - ea> (at P_i+1).
struct EdgeResiduals {
  int count = 1;
  double r[2] = {0, 0};
  Eigen::Vector3d ga[2], gb[2];
};

inline EdgeResiduals edge_residuals(const Eigen::Vector3d& ea, const Eigen::Vector3d& eb, double sw,
                                    bool midpoint) {
  EdgeResiduals res;
  if (midpoint) {
    constexpr double s = 0.70710678118654752;  // 1 / sqrt(2)
    res.count = 1;
    res.r[0] = sw * s * (eb.squaredNorm() - ea.squaredNorm());
    res.ga[0] = (-2.0 * s * sw) * ea;
    res.gb[0] = (2.0 * s * sw) * eb;
  } else {
    const Eigen::Vector3d d = eb - ea;
    res.count = 2;
    res.r[0] = sw * ea.dot(d);
    res.r[1] = sw * eb.dot(d);
    res.ga[0] = sw * (eb - 2.0 * ea);
    res.gb[0] = sw * ea;
    res.ga[1] = -sw * eb;
    res.gb[1] = sw * (2.0 * eb - ea);
  }
  return res;
}

double path_energy_impl(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                        const std::vector<Eigen::MatrixX3d>& frames, double lambda, bool midpoint,
                        const Progress* progress) {
  const int steps = static_cast<int>(frames.size()) - 1;
  if (steps <= 0) return 0.0;
  // Per-step sums, added in a fixed order (the result does not depend on the
  // thread schedule, so the monotonicity tests compare like with like).
  std::vector<double> per_step(steps, 0.0);
  for_frames(0, steps, progress, "interpolation", [&](int i) {
    const Eigen::MatrixX3d& A = frames[i];
    const Eigen::MatrixX3d& B = frames[i + 1];
    double energy = 0;
    for (int e = 0; e < E.rows(); ++e) {
      const Eigen::Vector3d ea = A.row(E(e, 0)) - A.row(E(e, 1));
      const Eigen::Vector3d eb = B.row(E(e, 0)) - B.row(E(e, 1));
      const EdgeResiduals res = edge_residuals(ea, eb, std::sqrt(weight(e)), midpoint);
      for (int k = 0; k < res.count; ++k) energy += res.r[k] * res.r[k];
    }
    per_step[i] = energy + 2.0 * lambda * (B - A).squaredNorm();
  });
  return std::accumulate(per_step.begin(), per_step.end(), 0.0);
}

// Per-edge weights 1 / lbar_e^4 with lbar_e^2 = (l_e(P0)^2 + l_e(P1)^2) / 2, so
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

// The path energy as a nonlinear least-squares problem over the n
// intermediate frames, matrix-free. Unknowns: x(3 ((j - 1) V + v) + c) for
// frame j = 1..n, vertex v, coordinate c (frames 0 and n + 1 are fixed).
// Residual rows: edge_residuals() per step and edge, and sqrt(2 lambda) (P_i+1
// - P_i)_v. Step i involves frames i and i + 1 only, so J^T J is
// block-tridiagonal in time; frame j gets the contributions of steps j - 1
// (as the step's end) and j (as its start), computed frame by frame in
// parallel without write conflicts.
class GeodesicProblem {
 public:
  GeodesicProblem(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight, int nv, int n, double lambda,
                  bool midpoint, const Progress* progress)
      : E_(E),
        sqrt_weight_(weight.cwiseSqrt()),
        nv_(nv),
        n_(n),
        lambda_(lambda),
        midpoint_(midpoint),
        progress_(progress) {}

  long size() const { return 3L * nv_ * n_; }

  // g = J^T r at frames (the energy's gradient is 2 g).
  void gradient(const std::vector<Eigen::MatrixX3d>& frames, Eigen::VectorXd& g) const {
    g.setZero(size());
    for_frames(1, n_ + 1, progress_, kStage, [&](int j) { accumulate_frame(j, frames, nullptr, g); });
  }

  // y = J^T J x at frames.
  void gauss_newton_product(const std::vector<Eigen::MatrixX3d>& frames, const Eigen::VectorXd& x,
                            Eigen::VectorXd& y) const {
    y.setZero(size());
    for_frames(1, n_ + 1, progress_, kStage, [&](int j) { accumulate_frame(j, frames, &x, y); });
  }

 private:
  // Displacement of edge e in frame j under direction x (zero for the fixed frames).
  Eigen::Vector3d edge_direction(const Eigen::VectorXd& x, int j, int e) const {
    if (j < 1 || j > n_) return Eigen::Vector3d::Zero();
    const long base = 3L * (j - 1) * nv_;
    return x.segment<3>(base + 3L * E_(e, 0)) - x.segment<3>(base + 3L * E_(e, 1));
  }
  Eigen::Vector3d vertex_value(const Eigen::VectorXd& x, int j, int v) const {
    if (j < 1 || j > n_) return Eigen::Vector3d::Zero();
    return x.segment<3>(3L * ((j - 1) * nv_ + v));
  }

  // Frame j's rows of J^T r (x == nullptr) or of J^T J x.
  void accumulate_frame(int j, const std::vector<Eigen::MatrixX3d>& frames, const Eigen::VectorXd* x,
                        Eigen::VectorXd& out) const {
    const long base = 3L * (j - 1) * nv_;
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? j - 1 : j;  // step i: frames i, i + 1; frame j is its end (side 0) or start (1)
      const Eigen::MatrixX3d& A = frames[i];
      const Eigen::MatrixX3d& B = frames[i + 1];
      for (int e = 0; e < E_.rows(); ++e) {
        const Eigen::Vector3d ea = A.row(E_(e, 0)) - A.row(E_(e, 1));
        const Eigen::Vector3d eb = B.row(E_(e, 0)) - B.row(E_(e, 1));
        const EdgeResiduals res = edge_residuals(ea, eb, sqrt_weight_(e), midpoint_);
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        if (x) {
          const Eigen::Vector3d da = edge_direction(*x, i, e), db = edge_direction(*x, i + 1, e);
          for (int k = 0; k < res.count; ++k) {
            const double c = res.ga[k].dot(da) + res.gb[k].dot(db);
            sum += c * (side == 0 ? res.gb[k] : res.ga[k]);
          }
        } else {
          for (int k = 0; k < res.count; ++k) sum += res.r[k] * (side == 0 ? res.gb[k] : res.ga[k]);
        }
        out.segment<3>(base + 3L * E_(e, 0)) += sum;
        out.segment<3>(base + 3L * E_(e, 1)) -= sum;
      }
    }
    // L2 term 2 lambda sum_i ||P_i+1 - P_i||^2.
    const double w = 2.0 * lambda_;
    for (int v = 0; v < nv_; ++v) {
      Eigen::Vector3d value;
      if (x) {
        value = 2.0 * vertex_value(*x, j, v) - vertex_value(*x, j - 1, v) - vertex_value(*x, j + 1, v);
      } else {
        value = 2.0 * Eigen::Vector3d(frames[j].row(v)) - Eigen::Vector3d(frames[j - 1].row(v)) -
                Eigen::Vector3d(frames[j + 1].row(v));
      }
      out.segment<3>(base + 3L * v) += w * value;
    }
  }

  const Eigen::MatrixX2i& E_;
  Eigen::VectorXd sqrt_weight_;
  int nv_, n_;
  double lambda_;
  bool midpoint_;
  const Progress* progress_;
};

// R_jv for frames j = 1..n: the rotation of the polar decomposition of the
// sum over the edges (v, u) of w_e e_j e_0^T (the local step of
// as-rigid-as-possible fitting), frame-major (n V).
std::vector<Eigen::Matrix3d> fit_vertex_rotations(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                                                  const std::vector<Eigen::MatrixX3d>& frames,
                                                  const Progress* progress) {
  const int n = static_cast<int>(frames.size()) - 2;
  const int nv = static_cast<int>(frames[0].rows());
  std::vector<Eigen::Matrix3d> rotations(static_cast<std::size_t>(std::max(n, 0)) * nv);
  const Eigen::MatrixX3d& P0 = frames[0];
  for_frames(1, n + 1, progress, kStage, [&](int j) {
    std::vector<Eigen::Matrix3d> S(nv, Eigen::Matrix3d::Zero());
    for (int e = 0; e < E.rows(); ++e) {
      const int a = E(e, 0), b = E(e, 1);
      const Eigen::Vector3d e0 = P0.row(a) - P0.row(b), ej = frames[j].row(a) - frames[j].row(b);
      const Eigen::Matrix3d C = weight(e) * ej * e0.transpose();
      S[a] += C;
      S[b] += C;
    }
    for (int v = 0; v < nv; ++v) rotations[static_cast<std::size_t>(j - 1) * nv + v] = polar_rotation(S[v]);
  });
  return rotations;
}

// Preconditioner for J^T J, factorised once. If every frame were P0 moved
// rigidly, with vertex v of frame j rotated by R_jv, the Gauss-Newton matrix
// would be exactly
//   H = R (T (x) K0) R^T,
// T = tridiag(-1, 2, -1) the n by n second difference in time, K0 half the
// diagonal block of a path that stays at P0 (the metric's stiffness at P0:
// sum over edges of w_e e e^T blocks, stiff along edges, soft in bending,
// only lambda in the null space), R = blockdiag(R_jv) orthogonal: frame j's
// diagonal block is 2 R_j K0 R_j^T and the coupling of neighbours -R_j K0
// R_j+1^T. So P = R (T (x) K0) R^T keeps the metric's strong anisotropy
// aligned with the current edges (a rotation-blind T (x) K0 does not: for a
// leg that turns by 20 degrees the stiff edge direction of one frame falls
// into the soft bending directions of another, and CG stalls), costs one
// sparse Cholesky factorisation of K0 (3 V by 3 V), and is inverted through
// T's eigenvectors (the discrete sine transform Q): P^-1 = R (Q (x) I)
// (Lambda^-1 (x) K0^-1) (Q (x) I) R^T, i.e. one solve with n right-hand sides.
// Q is known in closed form, Q_jk = sqrt(2 / (n + 1)) sin(pi (j + 1) (k + 1) /
// (n + 1)), and is applied kSineBlock columns at a time, each block generated
// when needed: n kSineBlock numbers instead of n^2 (80 GB for 100000 frames).
// From kFastSineFrames frames on, each row is transformed by an FFT of its
// odd extension instead (O(n log n) per row, not O(n^2): 100000 frames would
// take hours the dense way); below, the products are those of the dense Q.
// R_jv: the rotation of the polar decomposition of sum over the edges (v, u)
// of w_e e_j e_0^T (the local step of as-rigid-as-possible fitting).
// Isotropic variant (the default, InterpolationOptions::isotropic_preconditioner):
// K0 = K0_iso (x) I3, each edge's block 2 w_e e e^T replaced by 2 w_e |e|^2 I.
// It has no stiff direction to misalign, and its factor is V by V (the
// elephant's: 1/9 of the entries, about 1/27 of the flops): measured on the
// Sumner and elephant paths it is 3-6x faster and ends at a lower path energy
// in the same 3 Gauss-Newton steps (BENCHMARKS.md, "Geodesic preconditioner").
class RotatedTimeKroneckerPreconditioner {
 public:
  // isotropic: K0 is V by V, the scalar stiffness of K0 (x) I3.
  RotatedTimeKroneckerPreconditioner(const Eigen::SparseMatrix<double>& K0, int n, bool isotropic = false)
      : n_(n),
        nv_(static_cast<int>(isotropic ? K0.rows() : K0.rows() / 3)),
        isotropic_(isotropic),
        // Supernodal only for the large factors (measured with OpenBLAS on 2
        // cores: the horse's 25k system, flops / nnz(L) = 105, factorises and
        // solves 2x faster simplicial; the elephant's 127k, ratio 226, is
        // faster supernodal).
        cholesky_(true, 150.0) {
    cholesky_.analyze(K0);
    if (!cholesky_.factorize(K0))
      throw Error(ErrorKind::NumericalFailure,
                  "interpolate (geodesic): preconditioner (metric stiffness at P0) not positive definite");
    mu_.resize(n_);
    for (int k = 0; k < n_; ++k) mu_(k) = 2.0 - 2.0 * std::cos(M_PI * (k + 1) / (n_ + 1));
    if (n_ >= kFastSineFrames && largest_prime_factor(2 * (n_ + 1)) > 5) make_chirp(2 * (n_ + 1));
  }

  // R_jv, frame-major (n V), from fit_vertex_rotations().
  void set_rotations(std::vector<Eigen::Matrix3d> rotations) { rotations_ = std::move(rotations); }
  const char* backend() const { return cholesky_.backend(); }

  // z = P^-1 r (buffers kept between calls; one caller at a time).
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& z, const Progress* progress) const {
    const long m = 3L * nv_;
    R_.resize(m, n_);  // column j - 1 = frame j, rotated back to P0
    for_frames(0, n_, progress, kStage, [&](int j) {
      for (int v = 0; v < nv_; ++v)
        R_.col(j).segment<3>(3L * v) = rotation(j, v).transpose() * r.segment<3>(j * m + 3L * v);
    });
    Y_.resize(m, n_);
    times_sine_transform(R_, Y_, progress);
    for (int k = 0; k < n_; ++k) Y_.col(k) /= mu_(k);
    check_cancelled(progress, kStage);
    if (isotropic_) {
      // (K (x) I3)^-1 on each column: the 3 coordinates as 3 columns of a V-row system.
      Yi_.resize(nv_, 3L * n_);
      for (int k = 0; k < n_; ++k)
        for (int v = 0; v < nv_; ++v)
          for (int c = 0; c < 3; ++c) Yi_(v, 3L * k + c) = Y_(3L * v + c, k);
      cholesky_.solve_into(Yi_, Si_);
      S_.resize(m, n_);
      for (int k = 0; k < n_; ++k)
        for (int v = 0; v < nv_; ++v)
          for (int c = 0; c < 3; ++c) S_(3L * v + c, k) = Si_(v, 3L * k + c);
    } else {
      cholesky_.solve_into(Y_, S_);
    }
    times_sine_transform(S_, R_, progress);
    z.resize(r.size());
    for_frames(0, n_, progress, kStage, [&](int j) {
      for (int v = 0; v < nv_; ++v) z.segment<3>(j * m + 3L * v) = rotation(j, v) * R_.col(j).segment<3>(3L * v);
    });
  }


 private:
  static constexpr int kSineBlock = 64;
  static constexpr int kFastSineFrames = 256;

  const Eigen::Matrix3d& rotation(int j, int v) const { return rotations_[static_cast<std::size_t>(j) * nv_ + v]; }

  static int largest_prime_factor(int N) {
    int largest = 1;
    for (int p = 2; static_cast<long>(p) * p <= N; ++p)
      while (N % p == 0) largest = p, N /= p;
    return N > 1 ? std::max(largest, N) : largest;
  }

  // Bluestein's chirp-z: a DFT of any length N as a circular convolution of
  // power-of-two length M >= 2 N - 1, for the lengths whose large prime
  // factors make Eigen's FFT (kissfft) O(N p): 100000 frames, N = 200002 =
  // 2 x 100001 = 2 x 11 x 9091, took minutes per transform. With
  // c_m = exp(-i pi m^2 / N): X_k = c_k sum_j (y_j c_j) conj(c_(k-j)).
  void make_chirp(int N) {
    int M = 1;
    while (M < 2 * N - 1) M *= 2;
    chirp_M_ = M;
    chirp_.resize(static_cast<std::size_t>(N));
    for (int m = 0; m < N; ++m) {
      // m^2 mod 2N keeps the angle exact for large m.
      const long long q = (static_cast<long long>(m) * m) % (2LL * N);
      chirp_[static_cast<std::size_t>(m)] = std::polar(1.0, -M_PI * static_cast<double>(q) / N);
    }
    std::vector<std::complex<double>> b(static_cast<std::size_t>(M), 0.0);
    b[0] = std::conj(chirp_[0]);
    for (int m = 1; m < N; ++m)
      b[static_cast<std::size_t>(m)] = b[static_cast<std::size_t>(M - m)] = std::conj(chirp_[static_cast<std::size_t>(m)]);
    Eigen::FFT<double> fft;
    fft.fwd(chirp_filter_, b);
  }

  // out = in Q (in, out 3 V by n), Q's columns generated kSineBlock at a time
  // (Q is symmetric, so its column block is the rows' block too).
  void times_sine_transform(const Eigen::MatrixXd& in, Eigen::MatrixXd& out, const Progress* progress) const {
    if (n_ >= kFastSineFrames) return fast_sine_transform(in, out, progress);
    const double scale = std::sqrt(2.0 / (n_ + 1));
    for (int k0 = 0; k0 < n_; k0 += kSineBlock) {
      check_cancelled(progress, kStage);
      const int cols = std::min(kSineBlock, n_ - k0);
      Q_block_.resize(n_, cols);
      for (int c = 0; c < cols; ++c) {
        const int k = k0 + c;
        for (int j = 0; j < n_; ++j) Q_block_(j, c) = scale * std::sin(M_PI * (j + 1) * (k + 1) / (n_ + 1));
      }
      out.middleCols(k0, cols).noalias() = in * Q_block_;
    }
  }

  // The same by the FFT, row by row: with y = (0, x_0 .. x_n-1, 0, -x_n-1 ..
  // -x_0) of length N = 2 (n + 1), Y = FFT(y) has Y_k+1 = -2i sum_j x_j
  // sin(pi (j + 1) (k + 1) / (n + 1)), so (x Q)_k = -sqrt(2 / (n + 1)) Im(Y_k+1) / 2.
  void fast_sine_transform(const Eigen::MatrixXd& in, Eigen::MatrixXd& out, const Progress* progress) const {
    const Eigen::Index rows = in.rows();
    const int N = 2 * (n_ + 1);
    const double scale = -0.5 * std::sqrt(2.0 / (n_ + 1));
    constexpr Eigen::Index kRowBatch = 256;  // rows between polls of cancellation
    for (Eigen::Index r0 = 0; r0 < rows; r0 += kRowBatch) {
      check_cancelled(progress, kStage);
      tbb::parallel_for(tbb::blocked_range<Eigen::Index>(r0, std::min(rows, r0 + kRowBatch), 16),
                        [&](const tbb::blocked_range<Eigen::Index>& range) {
                          // One FFT object (and so one plan) per thread, kept between calls.
                          Eigen::FFT<double>& fft = chirp_M_ ? complex_ffts_.local() : real_ffts_.local();
                          if (!chirp_M_) {
                            fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
                            std::vector<double> y(static_cast<std::size_t>(N), 0.0);
                            std::vector<std::complex<double>> Y(static_cast<std::size_t>(N / 2 + 1));
                            for (Eigen::Index r = range.begin(); r != range.end(); ++r) {
                              for (int j = 0; j < n_; ++j) {
                                y[static_cast<std::size_t>(j + 1)] = in(r, j);
                                y[static_cast<std::size_t>(N - 1 - j)] = -in(r, j);
                              }
                              fft.fwd(Y.data(), y.data(), N);
                              for (int k = 0; k < n_; ++k)
                                out(r, k) = scale * Y[static_cast<std::size_t>(k + 1)].imag();
                            }
                            return;
                          }
                          const auto M = static_cast<std::size_t>(chirp_M_);
                          std::vector<std::complex<double>> a(M), A(M);
                          for (Eigen::Index r = range.begin(); r != range.end(); ++r) {
                            std::fill(a.begin(), a.end(), std::complex<double>(0.0));
                            for (int j = 0; j < n_; ++j) {  // y_j c_j of the odd extension
                              const auto lo = static_cast<std::size_t>(j + 1), hi = static_cast<std::size_t>(N - 1 - j);
                              a[lo] = in(r, j) * chirp_[lo];
                              a[hi] = -in(r, j) * chirp_[hi];
                            }
                            fft.fwd(A, a);
                            for (std::size_t m = 0; m < M; ++m) A[m] *= chirp_filter_[m];
                            fft.inv(a, A);  // scaled by 1 / M
                            for (int k = 0; k < n_; ++k) {
                              const auto i = static_cast<std::size_t>(k + 1);
                              out(r, k) = scale * (chirp_[i] * a[i]).imag();
                            }
                          }
                        });
    }
  }

  int n_, nv_;
  bool isotropic_ = false;
  mutable Eigen::MatrixXd Yi_, Si_;  // isotropic: V by 3 n
  detail::SparseCholesky cholesky_;
  Eigen::VectorXd mu_;  // eigenvalues of T
  std::vector<Eigen::Matrix3d> rotations_;  // frame-major, n V
  mutable Eigen::MatrixXd R_, Y_, S_;        // 3 V by n work space of apply()
  mutable Eigen::MatrixXd Q_block_;          // n by kSineBlock columns of Q
  mutable tbb::enumerable_thread_specific<Eigen::FFT<double>> real_ffts_, complex_ffts_;  // plans are per thread
  int chirp_M_ = 0;                          // Bluestein's convolution length, 0: plain FFT
  std::vector<std::complex<double>> chirp_;  // c_m, m < N
  std::vector<std::complex<double>> chirp_filter_;  // FFT of conj(c), circular, length M
};

// Inexact (truncated) Gauss-Newton: each step solves J^T J d = -J^T r by
// preconditioned conjugate gradients to a relative residual eta (Eisenstat and
// Walker 1996, choice 2), matrix-free; CG iterates started at 0 are descent
// directions for any number of iterations, and a backtracking line search on
// the true path energy keeps E non-increasing.
// K0 of the preconditioner, 3 V by 3 V, lower triangle, assembled straight
// into compressed columns: half the Gauss-Newton diagonal block of a path
// that stays at P0. With ea = eb = e both metrics give 4 w_e e e^T per edge
// and frame, so K0 = sum over edges of the blocks 2 w_e e e^T (at (a, a),
// (b, b), and minus at (a, b)) plus (2 lambda + shift) I.
Eigen::SparseMatrix<double> metric_stiffness(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                                             const Eigen::MatrixX3d& P0, double diagonal) {
  const int nv = static_cast<int>(P0.rows());
  std::vector<std::vector<std::pair<int, int>>> later(nv);  // (neighbour v > w, edge)
  for (int e = 0; e < E.rows(); ++e) {
    const int lo = std::min(E(e, 0), E(e, 1)), hi = std::max(E(e, 0), E(e, 1));
    if (lo != hi) later[lo].emplace_back(hi, e);
  }
  std::vector<int> outer(3L * nv + 1, 0);
  for (int w = 0; w < nv; ++w) {
    std::sort(later[w].begin(), later[w].end());
    for (int c = 0; c < 3; ++c) outer[3 * w + c + 1] = outer[3 * w + c] + (3 - c) + 3 * static_cast<int>(later[w].size());
  }
  Eigen::SparseMatrix<double> K(3 * nv, 3 * nv);
  K.resizeNonZeros(outer.back());
  std::copy(outer.begin(), outer.end(), K.outerIndexPtr());
  int* inner = K.innerIndexPtr();
  double* values = K.valuePtr();
  std::vector<Eigen::Matrix3d> diag(nv, diagonal * Eigen::Matrix3d::Identity());
  std::vector<Eigen::Matrix3d> block(E.rows());
  for (int e = 0; e < E.rows(); ++e) {
    const Eigen::Vector3d d = P0.row(E(e, 0)) - P0.row(E(e, 1));
    block[e] = 2.0 * weight(e) * d * d.transpose();
    diag[E(e, 0)] += block[e];
    diag[E(e, 1)] += block[e];
  }
  for (int w = 0; w < nv; ++w)
    for (int c = 0; c < 3; ++c) {
      int k = outer[3 * w + c];
      for (int r = c; r < 3; ++r) {
        inner[k] = 3 * w + r;
        values[k++] = diag[w](r, c);
      }
      for (const auto& [v, e] : later[w])
        for (int r = 0; r < 3; ++r) {
          inner[k] = 3 * v + r;
          values[k++] = -block[e](r, c);
        }
    }
  return K;
}

// The isotropic K0 (InterpolationOptions::isotropic_preconditioner): V by V,
// lower triangle, K0_iso (x) I3 with each edge's block 2 w_e e e^T replaced by
// 2 w_e |e|^2 I (its largest eigenvalue), plus the same diagonal.
Eigen::SparseMatrix<double> isotropic_metric_stiffness(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                                                       const Eigen::MatrixX3d& P0, double diagonal) {
  const int nv = static_cast<int>(P0.rows());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(3 * static_cast<std::size_t>(E.rows()) + nv);
  for (int v = 0; v < nv; ++v) t.emplace_back(v, v, diagonal);
  for (int e = 0; e < E.rows(); ++e) {
    const int a = E(e, 0), b = E(e, 1);
    if (a == b) continue;
    const double k = 2.0 * weight(e) * (P0.row(a) - P0.row(b)).squaredNorm();
    t.emplace_back(a, a, k);
    t.emplace_back(b, b, k);
    t.emplace_back(std::max(a, b), std::min(a, b), -k);
  }
  Eigen::SparseMatrix<double> K(nv, nv);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

// The preconditioner's factor; it needs only P0, so it is built while the
// starting path is computed.
Preconditioner geodesic_preconditioner(
    const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight, const Eigen::MatrixX3d& P0, double lambda, int n,
    const InterpolationOptions& options) {
  const double h = mean_edge_length(E, P0);
  const double shift = h > 0 ? options.preconditioner_damping / (h * h) : options.preconditioner_damping;
  if (options.isotropic_preconditioner)
    return Preconditioner(new RotatedTimeKroneckerPreconditioner(
        isotropic_metric_stiffness(E, weight, P0, 2.0 * lambda + shift), n, true));
  return Preconditioner(
      new RotatedTimeKroneckerPreconditioner(metric_stiffness(E, weight, P0, 2.0 * lambda + shift), n));
}

void PreconditionerDeleter::operator()(RotatedTimeKroneckerPreconditioner* p) const { delete p; }

void geodesic_refine(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight, double lambda,
                     std::vector<Eigen::MatrixX3d>& frames, const InterpolationOptions& options,
                     RotatedTimeKroneckerPreconditioner* preconditioner_ptr, std::vector<Eigen::Matrix3d> rotations,
                     InterpolationResult& result, Progress* progress) {
  const int n = static_cast<int>(frames.size()) - 2;
  const int nv = static_cast<int>(frames[0].rows());
  const bool midpoint = options.metric_at == PathMetric::Midpoint;
  double energy = path_energy_impl(E, weight, frames, lambda, midpoint, progress);
  result.energy.push_back(energy);
  if (n == 0 || options.max_iterations == 0 || !preconditioner_ptr) return;
  const GeodesicProblem problem(E, weight, nv, n, lambda, midpoint, progress);
  preconditioner_ptr->set_rotations(std::move(rotations));
  const RotatedTimeKroneckerPreconditioner& preconditioner = *preconditioner_ptr;

  auto t0 = Clock::now();
  Eigen::VectorXd g, x, r, z, p, Hp;
  std::vector<Eigen::MatrixX3d> trial(frames);
  double eta = options.cg_tolerance;
  double g_norm_prev = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    check_cancelled(progress, kStage);
    problem.gradient(frames, g);
    const double g_norm = g.norm();
    if (!(g_norm > 0)) break;
    if (it > 0) {  // Eisenstat-Walker choice 2, safeguarded
      const double ratio = g_norm / g_norm_prev;
      eta = std::min(options.cg_tolerance, std::max(0.9 * ratio * ratio, 0.9 * eta * eta));
    }
    g_norm_prev = g_norm;
    // PCG on J^T J x = -g from x = 0.
    x.setZero(g.size());
    r = -g;
    preconditioner.apply(r, z, progress);
    p = z;
    double rz = r.dot(z);
    for (int k = 0; k < options.cg_max_iterations; ++k) {
      check_cancelled(progress, kStage);
      problem.gauss_newton_product(frames, p, Hp);
      const double pHp = p.dot(Hp);
      if (!(pHp > 0)) break;
      const double alpha = rz / pHp;
      x += alpha * p;
      r -= alpha * Hp;
      ++result.cg_iterations;
      if (r.norm() <= eta * g_norm) break;
      preconditioner.apply(r, z, progress);
      const double rz_new = r.dot(z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
    }
    // Backtracking (Armijo on the directional derivative 2 g.x of E).
    const double slope = 2.0 * g.dot(x);
    double step = 1.0;
    double trial_energy = energy;
    bool accepted = false;
    for (int halvings = 0; halvings < 30 && slope < 0; ++halvings) {
      for (int i = 1; i <= n; ++i) {
        if (i % kFrameBatch == 0) check_cancelled(progress, kStage);
        trial[i] = frames[i] + step * Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
                                          x.data() + 3L * (i - 1) * nv, nv, 3);
      }
      trial_energy = path_energy_impl(E, weight, trial, lambda, midpoint, progress);
      if (trial_energy <= energy + 1e-4 * step * slope) {
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted || !(trial_energy <= energy)) break;  // no descent left at round-off level
    const double change = (energy - trial_energy) / std::max(energy, 1e-300);
    std::swap(frames, trial);
    energy = trial_energy;
    result.energy.push_back(energy);
    ++result.iterations;
    report(progress, kStage, double(it + 1) / options.max_iterations);
    if (change < options.relative_tolerance) break;
  }
  result.seconds_refine = std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace cagex::interpolation_internal
