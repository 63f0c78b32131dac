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
//      fitted to the part's S1 positions by the same regularised least
//      squares as the global cage (CageFitter, the same FitOptions and the
//      run's coordinate kind); a part whose local fit is not better is left
//      to the global cage;
//   3. the results are blended on T0 with partition-of-unity weights: each
//      caged part's membership diffused over T0's surface by one implicit
//      heat step (M + tau S) D = M indicator (S the cotangent / polygon
//      stiffness of laplacian.h, M the lumped vertex areas, sqrt(tau) = the
//      blend width, fit.local_blend of T0's diagonal), times a C1 falloff
//      that is 0 on the box (inflated by three widths) and 1 two widths
//      inside it; the global cage takes w_0 = 1 - sum_k w_k:
//        T1 = w_0 T1_global + sum_k w_k T1_k.
// Off by default (BENCHMARKS.md "Local cages (issue 15)" has the measurement).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"

namespace cagex {

struct LocalCageOptions {
  // On by default, 4 parts and blend 0.03: chosen by leave-one-pose-out on
  // the Sumner pairs over both coordinate kinds and every setting (MVC 4 /
  // 0.03 on most held-out poses; BENCHMARKS.md "Local cages (issue 15)").
  bool enabled = true;  // fit.local_cages
  int parts = 4;        // fit.local_parts: rigid motions the source is segmented with
  // fit.local_blend: the blend's length scale (the heat step's sqrt(tau) and
  // the boxes' falloff depth / 2) as a fraction of T0's bounding-box diagonal.
  double blend = 0.03;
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
  // RMS over the part's S0 points of |f(V) - S1| / S1's bounding-box
  // diagonal: of the global cage's fit, and of the local cage's (0 when not fitted).
  double global_residual_relative = 0;
  double local_residual_relative = 0;
  int target_weighted = 0;  // T0 vertices with a weight of at least 0.01 of this local cage
};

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
  double seconds = 0;
};

// S0, S1: the aligned source poses (S0's faces); coords_s0 and deformed_V:
// the global cage's source coordinates and fitted cage (its residual ranks
// the parts); segmentation: segment_rigid_parts(S0, S1.V, ...). T0: the
// target, T1_global: its global transfer (where local weights are zero).
LocalCages fit_local_cages(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, const RigidSegmentation& segmentation,
                           const CageCoordinates& coords_s0, const Cage& cage, const Eigen::MatrixX3d& deformed_V,
                           const SurfaceMesh& T0, const Eigen::MatrixX3d& T1_global, CoordinateKind kind,
                           const CoordinateOptions& coord_options, const FitOptions& fit, double blend,
                           Progress* progress = nullptr);

// w_0 T1_global + sum_k w_k positions_k.
Eigen::MatrixX3d blend_local_cages(const LocalCages& local, const Eigen::MatrixX3d& T1_global);

}  // namespace cagex
