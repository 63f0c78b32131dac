// Shape-preserving refinement of a transferred target (beyond the paper: its
// linear cage map flattens and swells limbs, Meng et al. Fig. 12):
// as-rigid-as-possible (Sorkine and Alexa 2007) towards T0's local shape with
// a weak pull to the transfer T1,
//
//   E(x, R) = sum_i sum_{j in N(i)} w_ij |(x_i - x_j) - R_i (p_i - p_j)|^2
//             + sum_i lambda_i |x_i - x1_i|^2,
//
// p = T0 (rest), x1 = T1, w_ij the clamped cotangent weights of T0
// (laplacian.h: Pinkall-Polthier for triangles, Bunge et al. 2020 for
// polygons, where N(i) are the vertices sharing a polygon with i), and
// lambda_i = weight * A_i / A (A_i the vertex's area on T0, A the total): the
// pull is weight times the area-weighted mean squared distance to T1, so
// weight is dimensionless and means the same at any resolution and in any
// units (both terms are lengths squared). Local/global alternation: R_i =
// the rotation of the polar decomposition of sum_j w_ij (x_i - x_j)(p_i -
// p_j)^T (nearest_rotation, rotation.h), then (2 K + Lambda) x = 2 b +
// Lambda x1 with K the weighted graph Laplacian of w and
// b_i = sum_j w_ij (R_i + R_j) / 2 (p_i - p_j);
// 2 K + Lambda is factorised once, both steps minimise E exactly, so the
// energy never increases.
//
// Fold repair: faces still inverted after the alternation (folds.h) are
// repaired locally, each cluster (a connected piece of their k-ring
// neighbourhood) on its own: the neighbourhood is re-placed by T0's under
// the best rigid motion onto its border, then a few ARAP iterations with the
// border held fixed; a cluster's repair is kept only when it lowers the
// number of inverted faces there, and the ring is grown (up to
// repair_max_rings) when no cluster improves.
//
// Area repair: then the faces whose area changed by more than a factor
// 2^area_band either way (a limb flattened into a blade, a swollen foot) are
// repaired the same way, cluster by cluster, one pass each on 1, 2, 4 rings
// up to area_max_rings; a region is kept when the faces it moves cost less
// (1 per face out of the band plus its distance, in log2) and no face within
// a ring of it folds that was not folded; a cluster of more than 2 % of the
// faces (a part whose area changed as a whole) is left. The candidates of a
// pass are made in parallel and kept in order, with the serial result. The
// folds it judges locally; the result's count is the whole mesh's after the
// fold repair, kept up to date.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "cagex/shape/laplacian.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"

namespace cagex {

struct RefineOptions {
  // Dimensionless weight of the pull to T1 (lambda above). As it goes to 0
  // the exact minimiser is T0 moved rigidly; large keeps T1. Chosen by
  // leave-one-pose-out on the Sumner pairs with the stopping rule below
  // (BENCHMARKS.md, "Refinement"): 30.
  double weight = 30;
  // Stop when one local/global step lowers the energy by less than this
  // fraction, (E_k-1 - E_k) / E_k-1 < tol, or after max_iterations. ARAP
  // from T1 first restores the local shape (the cross-sections: most of the
  // energy, in a few steps) and then creeps towards T0's rigid pose; 1 %
  // per step is where the first phase ends (10 to 20 steps on the Sumner
  // pairs), not a figure tuned to them.
  int max_iterations = 100;
  double relative_tolerance = 1e-2;
  // Local repair of the faces that remain inverted.
  bool repair_folds = true;
  int repair_max_rings = 8;     // the neighbourhood grows 1, 2, ... rings
  int repair_iterations = 10;   // local ARAP steps per attempt
  // Area repair (after the fold repair): the faces whose area change
  // |log2(a / a0)| exceeds area_band (issue 15's band for the limbs'
  // thickness; 0: off) are repaired as the folds are, on 1, 2, 4 rings up
  // to area_max_rings (BENCHMARKS.md, "Area repair": 8 rings raised cat ->
  // lion 01's error by 6 % and broke the horse's 50 ms).
  double area_band = 0.5;
  int area_max_rings = 4;
  LaplacianOptions laplacian;   // clamp of the cotangent weights
};

struct RefineResult {
  Eigen::MatrixX3d X;          // #V by 3 refined positions
  std::vector<double> energy;  // energy[0] at x1 (with its best rotations), then per iteration
  int iterations = 0;
  bool warm_started = false;   // started from the warm start (ShapeRefiner::refine), not from x1
  bool converged = false;      // stopped by relative_tolerance
  int inverted_before = 0;     // inverted faces of T1
  int inverted_after_arap = 0; // after the alternation, before the repair
  int inverted_after = 0;      // after the repair (the result)
  int repaired_regions = 0;    // regions whose repair was kept
  int outside_band_before = 0;    // faces out of +-area_band before the area repair
  int outside_band_after = 0;     // and after it (0 and 0 when it is off)
  int area_repaired_regions = 0;  // regions whose area repair was kept
  std::string repair_note;     // why folds remain (empty when none remain)
  // seconds_factorize: the weights, the pull and the factorisation of
  // 2 K + Lambda (ShapeRefiner's constructor: every result of one refiner
  // reports that one).
  double seconds_factorize = 0, seconds_solve = 0, seconds_repair = 0;
};

// The refinement of many transfers T1 of one target (a source sequence):
// the weights w_ij, the rest terms, the pull weights and the factorisation
// of 2 K + Lambda depend on T0 and the options only, so the constructor
// makes them once and each refine() runs the local/global alternation and
// the repairs alone. refine_shape(T0, T1, options) is
// ShapeRefiner(T0, options).refine(T1), to the bit.
// warm_start (#V by 3, e.g. the previous frame's T_ref moved by this frame's
// change of T1) is the starting point when its energy is lower than x1's
// (energy[0] is x1's either way; warm_started says which). T0 must outlive
// the refiner; refine() is not thread-safe (one solver workspace).
// Throws as refine_shape: the option checks and the factorisation in the
// constructor, the vertex counts and Cancelled in refine().
class ShapeRefiner {
 public:
  ShapeRefiner(const SurfaceMesh& T0, const RefineOptions& options = {}, Progress* progress = nullptr);
  ~ShapeRefiner();
  ShapeRefiner(const ShapeRefiner&) = delete;
  ShapeRefiner& operator=(const ShapeRefiner&) = delete;
  RefineResult refine(const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& warm_start = {},
                      Progress* progress = nullptr, int T1_inverted = -1) const;
  const RefineOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// T0  rest target (its faces and positions: the weights and the rest shape).
// T1  #V by 3 transferred positions (same vertex order as T0).
// Throws Error(Mismatch) if the vertex counts differ, Error(InvalidArgument)
// for weight <= 0 or negative counts, Error(NumericalFailure) if the
// factorisation fails, Error(Cancelled) through progress. T1_inverted: the
// number of inverted faces of T1 when the caller has it (the transfer's
// check), else -1 and it is counted here.
RefineResult refine_shape(const SurfaceMesh& T0, const Eigen::MatrixX3d& T1, const RefineOptions& options = {},
                          Progress* progress = nullptr, int T1_inverted = -1);

// E(x, R(x)) of the stated energy with the best rotations for x (for tests
// and reports), with the pull weight `weight` (RefineOptions::weight).
double refinement_energy(const SurfaceMesh& T0, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1,
                         double weight, const LaplacianOptions& laplacian = {});

}  // namespace cagex
