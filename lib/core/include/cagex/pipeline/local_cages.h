// Local cages (issue 15; the paper's future work, Meng et al. Sec. 6): one
// global low-resolution cage under-represents parts that move on their own
// (legs, neck, tail). Here
//   1. S0 is segmented into near-rigid parts of the source motion S0 -> S1
//      (aligned frame): Lloyd iterations of rigid motions (each vertex goes
//      to the part whose rigid motion best predicts its one-ring's motion,
//      each part's motion is refitted by Kabsch), deterministic seeds (the
//      vertex worst explained so far), connected components split, small
//      pieces merged into their neighbours;
//   2. every part that the global fit explains worse than the source as a
//      whole (its RMS global-fit residual above the source's) gets a local
//      cage: an inflated oriented box around its S0 points and the T0 points
//      that belong to it (T0 takes the part of its nearest aligned S0 point),
//      fitted to the part's S1 positions (and to those of the source points
//      within fit.local_margin blend widths around the part, inside its box,
//      so that it follows the source where the blend mixes it with its
//      neighbours) by the same regularised least squares as the global cage
//      (CageFitter, the same FitOptions and the run's coordinate kind); a
//      part whose local fit (on its own points) is not better is left to the
//      global cage;
//   3. the results are blended on T0 with partition-of-unity weights: each
//      caged part's membership diffused over T0's surface by one implicit
//      heat step (M + tau S) D = M indicator (S the cotangent / polygon
//      stiffness of laplacian.h, M the lumped vertex areas, sqrt(tau) = the
//      blend width, fit.local_blend of T0's diagonal), times a C1 falloff
//      that is 0 on the box (inflated by three widths) and 1 two widths
//      inside it; the global cage takes w_0 = 1 - sum_k w_k:
//        T1_lin = w_0 T1_global + sum_k w_k T1_k;
//   4. (fit.local_anchor > 0) the linear blend of two different motions
//      shrinks a joint the way linear blend skinning collapses an elbow, so
//      T1 is integrated from blended gradients instead: on every triangle of
//      T0 (polygons fanned) each map's deformation gradient J_m (the
//      triangle's edges and scaled normal, as in deformation transfer,
//      Sumner and Popovic 2004) is split by the polar decomposition
//      J_m = R_m S_m, the rotations are averaged as unit quaternions and the
//      stretches linearly with the face's weights, J = R S, and
//        min_x sum_f a_f |grad_f x - J_f|^2 + mu sum_i m_i |x_i - T1_lin,i|^2,
//      mu = 1 / (anchor x T0's diagonal)^2 (one factorisation per T0): the
//      blend follows the rotated gradients over lengths below the anchor
//      and the linear blend beyond. Where one map has all the weight the
//      result is that map's, exactly.
// On by default (BENCHMARKS.md "Local cages (issue 15)" has the measurement).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"

namespace cagex {

struct LocalCageOptions {
  // On by default, 6 parts, blend 0.03 and a fit margin of one blend width:
  // chosen by leave-one-pose-out on the Sumner pairs over both coordinate
  // kinds, every (parts, blend) of the grid and margins 0 and 1 (MVC 6 /
  // 0.03 / 1 on eight of the nine held-out poses; BENCHMARKS.md "Local
  // cages (issue 15)").
  bool enabled = true;  // fit.local_cages
  int parts = 6;        // fit.local_parts: rigid motions the source is segmented with
  // fit.local_blend: the blend's length scale (the heat step's sqrt(tau) and
  // the boxes' falloff depth / 2) as a fraction of T0's bounding-box diagonal.
  double blend = 0.03;
  // fit.local_margin: each local cage is fitted to its part's source points
  // and to the source points within this many blend widths around the part
  // (inside its box), so that in the blend zone it follows the source's
  // motion instead of extrapolating its part's.
  double margin = 1.0;
  // fit.local_anchor: 0, the linear blend; > 0, the gradient blend (4.
  // above) that holds to the linear one beyond this length, as a fraction of
  // T0's diagonal. Off by default: it keeps joints from collapsing but moves
  // the parts from where their cages put them (BENCHMARKS.md).
  double anchor = 0.0;
};

// Near-rigid parts of the motion S0 -> S1 (same vertex order, S0's faces).
struct RigidSegmentation {
  std::vector<int> part;  // per S0 vertex, 0 .. num_parts - 1, parts ordered by size (largest first)
  int num_parts = 0;
  std::vector<int> sizes;  // vertices per part
};
// parts: the number of rigid motions (>= 1). Deterministic. Throws
// Error(Mismatch) when S1 does not have S0's vertex count,
// Error(InvalidArgument) when parts < 1.
RigidSegmentation segment_rigid_parts(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, int parts);

struct LocalPartReport {
  int source_vertices = 0;  // S0 vertices of the part
  int target_vertices = 0;  // T0 vertices whose nearest aligned S0 vertex is in the part
  bool caged = false;       // a local cage moves (part of) T0 for this part
  std::string note;         // why not, when not caged
  int cage_vertices = 0;    // of its local cage (8: a box); 0 when not caged
  int fit_vertices = 0;     // S0 vertices its cage was fitted to: the part's and those within the margin; 0 when not fitted
  // RMS over the part's S0 points of |f(V) - S1| / S1's bounding-box
  // diagonal: of the global cage's fit, and of the local cage's (0 when not fitted).
  double global_residual_relative = 0;
  double local_residual_relative = 0;
  int target_weighted = 0;  // T0 vertices with a weight of at least 0.01 of this local cage
};

class GradientBlend;  // local_cages.cpp: the gradient blend's factorisation on T0

// The local cages of one target.
struct LocalCages {
  std::vector<LocalPartReport> parts;  // every part of the segmentation, largest first
  int caged_parts = 0;
  // Per caged part (in parts order): its weight on every T0 vertex and the
  // positions its cage gives them (rows with zero weight hold the global
  // result's positions). weights.col(0) is the global cage's; rows sum to 1.
  Eigen::MatrixXd weights;                   // T0 vertices by 1 + caged_parts
  std::vector<Eigen::MatrixX3d> positions;   // caged_parts of T0 vertices by 3
  std::vector<Cage> rest_cages, deformed_cages;
  // The gradient blend's factorisation (null: the linear blend).
  std::shared_ptr<const GradientBlend> gradient;
  double seconds = 0;
};

// S0, S1: the aligned source poses (S0's faces); coords_s0 and deformed_V:
// the global cage's source coordinates and fitted cage (its residual ranks
// the parts: run_pipeline and the window pass the fit before any cage
// correction, so that an edit does not change which parts are caged); segmentation: segment_rigid_parts(S0, S1.V, ...). T0: the
// target, T1_global: its global transfer (where local weights are zero).
LocalCages fit_local_cages(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, const RigidSegmentation& segmentation,
                           const CageCoordinates& coords_s0, const Cage& cage, const Eigen::MatrixX3d& deformed_V,
                           const SurfaceMesh& T0, const Eigen::MatrixX3d& T1_global, CoordinateKind kind,
                           const CoordinateOptions& coord_options, const FitOptions& fit,
                           const LocalCageOptions& options, Progress* progress = nullptr);

// The local cages of one target made once and posed many times (a source
// sequence): the parts, which of them are caged, their boxes, the fitters of
// their source rows, the weights on T0 and the target rows' coordinates are
// decided on one pose (S1, deformed_V: its global fit before any cage
// correction), and pose() fits the same boxes to another pose. Every frame
// thus has the same parts and weights (no part appears or drops between
// frames). fit_local_cages(...) is LocalCageRig(...).decided(T1_global), to
// the bit. S0, coords_s0, cage and T0 need not outlive the rig.
class LocalCageRig {
 public:
  LocalCageRig(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, const RigidSegmentation& segmentation,
               const CageCoordinates& coords_s0, const Cage& cage, const Eigen::MatrixX3d& deformed_V,
               const SurfaceMesh& T0, CoordinateKind kind, const CoordinateOptions& coord_options,
               const FitOptions& fit, const LocalCageOptions& options, Progress* progress = nullptr);
  ~LocalCageRig();
  LocalCageRig(const LocalCageRig&) = delete;
  LocalCageRig& operator=(const LocalCageRig&) = delete;
  // The deciding pose's local cages on T1_global (its global transfer).
  LocalCages decided(const Eigen::MatrixX3d& T1_global) const;
  // The boxes fitted to S1 (an aligned pose in S0's vertex order), on
  // T1_global (that pose's global transfer). Throws Error(Mismatch) when the
  // sizes differ. Thread-safe.
  LocalCages pose(const Eigen::MatrixX3d& S1, const Eigen::MatrixX3d& T1_global,
                  Progress* progress = nullptr) const;
  // The report of the deciding pose (parts, weights; no positions).
  const LocalCages& report() const;

 private:
  struct Box;
  struct Impl;
  LocalCages pose_with(const std::vector<Eigen::MatrixX3d>& deformed, const Eigen::MatrixX3d& T1_global,
                       double seconds) const;
  std::unique_ptr<Impl> impl_;
};

// The gradient blend's factorisation on T0 (fit_local_cages makes it when
// the anchor is positive); anchor_length in T0's units, > 0.
std::shared_ptr<const GradientBlend> make_gradient_blend(const SurfaceMesh& T0, double anchor_length);

// T1 on T0 from the global cage's T1_global and the local cages' positions:
// the linear blend w_0 T1_global + sum_k w_k positions_k, or its gradient
// blend when local.gradient is set.
Eigen::MatrixX3d blend_local_cages(const LocalCages& local, const Eigen::MatrixX3d& T1_global);

}  // namespace cagex
