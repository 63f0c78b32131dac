// Detail-preserving optimisation (Meng et al., "Shape Exploration of 3D
// Heterogeneous Models based on Cages", section 3.3, Eq. 5):
//
//   min_x  sum_v ( ||(L x)_v|| - ||delta_v(x0)|| )^2  +  omega^2 ||x - x1||^2
//
// x0 = T0 (rest target, gives L and the detail magnitudes r_v = ||delta_v(x0)||
// = ||(L x0)_v||), x1 = T1 (the cage transfer), L the row-normalised Laplacian
// of T0 (laplacian.h). Solved exactly by alternation (a block coordinate
// descent on ||L x - d||^2 + omega^2 ||x - x1||^2 with ||d_v|| = r_v):
//   d_v = r_v (L x)_v / ||(L x)_v||, then (L^T L + omega^2 I) x = L^T d + omega^2 x1,
// one Cholesky factorisation reused by every iteration; the energy never
// increases.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "cagex/shape/laplacian.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"

namespace cagex {

struct DetailOptions {
  // Weight of the data term. L is scale invariant, so omega is dimensionless:
  // small omega restores more detail and lets the shape drift more.
  double omega = 0.1;
  // A guard, not the stopping rule (relative_tolerance is): the alternation
  // converges linearly, the first iteration removes most of the energy and
  // later ones a few per cent each. After the refinement (the default), it
  // needs 20-53 iterations on the shared Sumner poses (horse -> camel 4-28,
  // cat -> lion 39-53) and 35 on the bundled example; a cap of 20 stopped
  // most of them early and warned on every run.
  int max_iterations = 100;
  // Stop when (E_k-1 - E_k) / E_k-1 falls below this.
  double relative_tolerance = 1e-3;
  // Where (L x)_v is tiny (below this fraction of r_v) or points to the other
  // side of the surface than on T0 (flip_fallback), use d_v = r_v s_v n_v(x)
  // (s_v the convex/concave sign of delta_v(x0) along T0's normal). An
  // iteration where the fallback would raise the energy is redone without it,
  // so the energy stays monotone.
  double tiny_fraction = 1e-6;
  bool flip_fallback = true;
  // After each alternation step, try x + beta (x - x_prev) (beta adapted
  // between 0.25 and 8) and keep it only if the energy is lower.
  bool extrapolation = true;
  // The pipeline's guard after Eq. 5 (optimize_target): around faces that
  // Eq. 5 pushed out of +-area_guard in log2(area / T0's area) while its
  // input had them inside, the input's positions are put back (as around
  // the faces it folds). 0.5 is issue 15's band for "keeps its thickness";
  // 0: folds alone.
  double area_guard = 0.5;
  LaplacianOptions laplacian;
};

struct DetailResult {
  Eigen::MatrixX3d X;           // #V by 3 optimised positions T_op
  std::vector<double> energy;   // energy[0] at x1, then after each iteration (non-increasing)
  int iterations = 0;
  bool converged = false;
  // | ||(L x)_v|| - r_v |, in model units, against T1 (before) and T_op (after).
  double detail_loss_mean_before = 0, detail_loss_max_before = 0;
  double detail_loss_mean_after = 0, detail_loss_max_after = 0;
  double seconds_factorize = 0;  // building L and factorising L^T L + omega^2 I
  double seconds_solve = 0;      // all iterations
  // Set by the pipeline's optimize_target: vertices put back at their input
  // positions around faces that Eq. 5 folded and its input had not.
  int reverted_vertices = 0;
  // Set by optimize_target: faces that Eq. 5 pushed out of the area guard's
  // band (before the input's positions were put back around them).
  int guarded_faces = 0;
};

// T0  rest target (its faces and positions define L and r).
// T1  #V by 3 positions of the transferred target (same vertex order as T0).
// Throws Error(Mismatch) if the vertex counts differ, Error(InvalidArgument)
// for omega <= 0, Error(NumericalFailure) if the factorisation fails,
// Error(Cancelled) through progress.
DetailResult optimize_detail(const SurfaceMesh& T0, const Eigen::MatrixX3d& T1,
                             const DetailOptions& options = {}, Progress* progress = nullptr);

// The same for many transfers T1 of one target (a sequence): the Laplacian,
// the detail magnitudes and the factorisation of L^T L + omega^2 I are made
// once by the constructor (seconds_factorize of every result reports that
// one), each optimize() runs the alternation alone. warm_start (#V by 3,
// e.g. the previous frame's T_op moved by this frame's change of T1) is the
// starting point when its energy is lower than T1's; the energy is reported
// from T1 either way. optimize_detail is DetailOptimizer(T0, options).optimize(T1).
// T0 must outlive the optimiser; optimize() is not thread-safe.
class DetailOptimizer {
 public:
  DetailOptimizer(const SurfaceMesh& T0, const DetailOptions& options = {}, Progress* progress = nullptr);
  ~DetailOptimizer();
  DetailOptimizer(const DetailOptimizer&) = delete;
  DetailOptimizer& operator=(const DetailOptimizer&) = delete;
  DetailResult optimize(const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& warm_start = {},
                        Progress* progress = nullptr) const;
  // Another omega (the window's slider): only the numeric factorisation of
  // L^T L + omega^2 I is redone (the Laplacian, the detail magnitudes and the
  // symbolic analysis are kept); the other options are replaced too. Throws
  // as the constructor; on a throw the optimiser keeps its old omega.
  void set_options(const DetailOptions& options);
  const DetailOptions& options() const;
  // True when an optimiser made with `a` can take `b` by set_options (only
  // omega and the iteration settings differ, not the Laplacian).
  static bool reusable(const DetailOptions& a, const DetailOptions& b);
  // detail_loss(T0, X) with this optimiser's Laplacian (no rebuild).
  Eigen::VectorXd detail_loss(const Eigen::MatrixX3d& X) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Per-vertex detail loss | ||(L X)_v|| - ||(L T0.V)_v|| |, #V, with L the
// row-normalised Laplacian of T0. The "v:detail_loss" colour map.
Eigen::VectorXd detail_loss(const SurfaceMesh& T0, const Eigen::MatrixX3d& X,
                            const LaplacianOptions& options = {});

}  // namespace cagex
