// Shape-space interpolation between two poses of one mesh (Meng et al.,
// section 3.4, Eq. 6): frames P_0 = P0, P_1 ... P_n, P_n+1 = P1, same faces.
//   Linear    P_i = (1 - t) P0 + t P1, t = i / (n + 1).
//   Arap      as-rigid-as-possible: per-(fan-)triangle deformation gradient
//             J = R S (polar decomposition), R(t) = slerp(I, R, t),
//             S(t) = (1 - t) I + t S, positions by one factorised
//             least-squares (Poisson) solve per frame (Alexa et al. 2000,
//             Xu et al. 2005 style gradient-domain interpolation).
//   Geodesic  Kilian, Mitra, Pottmann 2007, "Geometric modeling in shape
//             space": minimise the path energy
//               E = sum_i <<X_i, X_i>>_{P_i} + <<X_i, X_i>>_{P_i+1}, X_i = P_i+1 - P_i,
//             with the isometric metric <<X, X>>_P = sum over edges (p, q) of
//             w_e <p - q, X_p - X_q>^2 + lambda sum_v ||X_v||^2 (quads get a
//             diagonal edge; w_e = 1 / lbar_e^4, lbar_e^2 the mean of the
//             squared endpoint lengths, so each term is a relative strain and
//             short edges count as much as long ones), by an inexact
//             Gauss-Newton over all intermediate frames, starting from Arap:
//             each step solves J^T J d = -J^T r matrix-free by conjugate
//             gradients preconditioned with one factorised metric block
//             K0 at P0, coupled in time and turned by the per-vertex
//             rotations of the starting path (P = R (T x K0) R^T, see
//             interpolation.cpp), then backtracks on the true path energy.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "cagex/mesh/enum_names.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"

namespace cagex {

enum class InterpolationMethod { Linear, Arap, Geodesic };
inline constexpr EnumNames<InterpolationMethod, 3> kInterpolationMethodNames{{{InterpolationMethod::Geodesic, "geodesic"},
                                                                             {InterpolationMethod::Arap, "arap"},
                                                                             {InterpolationMethod::Linear, "linear"}}};
const char* to_string(InterpolationMethod method);  // "linear", "arap", "geodesic"
InterpolationMethod interpolation_method_from_string(const std::string& s);  // throws InvalidArgument

// Where the isometric metric of each step X_i = P_i+1 - P_i is evaluated.
//   Endpoints  Kilian et al. 2007 / paper Eq. 6: <<X_i,X_i>>_{P_i} + <<X_i,X_i>>_{P_i+1}.
//              Its residuals <e_i, e_i+1 - e_i> are not zero for a finite
//              rigid rotation step (they are |e|^2 (cos a - 1)), so on coarse
//              paths (few frames, large rotations) its minimiser shortens
//              edges by O(a^2) (about 2 % for 90 degrees in 6 steps).
//   Midpoint   2 <<X_i,X_i>>_{(P_i + P_i+1) / 2}: the same continuous path
//              energy, whose residual <(e_i + e_i+1) / 2, e_i+1 - e_i> =
//              (|e_i+1|^2 - |e_i|^2) / 2 vanishes exactly for rigid steps, so
//              its minimiser keeps lengths of near-isometric motions at any
//              frame count. The default.
enum class PathMetric { Midpoint, Endpoints };

struct InterpolationOptions {
  // The paper's Eq. 6 (Kilian et al. 2007); Arap is the fast starting path.
  InterpolationMethod method = InterpolationMethod::Geodesic;
  int frames = 3;  // n intermediate frames (>= 0)
  // Take the best similarity (rotation, uniform scale, translation; Umeyama
  // 1991) from P0 to P1 out before interpolating, and blend it back along the
  // path (rotation by slerp, scale geometrically, centroid linearly).
  bool blend_rigid = false;
  // Geodesic: lambda = l2_weight / (mean edge length of P0)^2. It only has to
  // remove the isometric metric's null space (bending of flat regions); larger
  // values pull the path towards the linear one.
  double l2_weight = 1e-6;
  PathMetric metric_at = PathMetric::Midpoint;
  // Geodesic: outer (inexact) Gauss-Newton steps tried. Each step is a
  // preconditioned conjugate-gradient solve of the Gauss-Newton system (at
  // most cg_max_iterations products with J^T J, no factorisation: the
  // preconditioner is factorised once per call) and a backtracking line
  // search. Starting from Arap, the first few steps give most of the (small)
  // energy decrease on near-isometric poses (horse, 3 frames: 328.2 -> 319.5
  // in 3 steps, 318.3 in 4; the direct solver needed 5 for 324.8).
  int max_iterations = 3;
  double relative_tolerance = 1e-4; // Geodesic: stop on relative energy change
  // Geodesic: CG stops at ||J^T J d + J^T r|| <= eta ||J^T r||, eta =
  // cg_tolerance on the first step, then the Eisenstat-Walker forcing term
  // (tighter as the gradient falls, never above cg_tolerance).
  double cg_tolerance = 0.1;
  int cg_max_iterations = 5;
  // Geodesic: the preconditioner's shift, relative to 1 / (mean edge length
  // of P0)^2 (the metric's stiffness along an edge is about 1 / length^2).
  // It damps the bending directions, where the isometric metric has only
  // the tiny l2 term and the Gauss-Newton model is poor, as a
  // Levenberg-Marquardt term would (0.1 to 1 descend fastest on the horse).
  double preconditioner_damping = 0.3;
  // Geodesic: the preconditioner's stiffness per edge isotropic (2 w_e |e|^2 I,
  // a V by V factor) instead of the metric's anisotropic 2 w_e e e^T (3 V by
  // 3 V): 3-6x faster and a lower path energy after the same steps on the
  // shared poses (BENCHMARKS.md, "Geodesic preconditioner").
  bool isotropic_preconditioner = true;
  // Bytes interpolate() may use (interpolation_memory_estimate()); more is
  // refused with Error(InvalidArgument) before anything is allocated. 0: the
  // memory available now (MemAvailable of /proc/meminfo; no limit where
  // that cannot be read).
  std::size_t memory_limit = 0;
};

struct InterpolationResult {
  std::vector<Eigen::MatrixX3d> frames;  // n + 2, frames.front() == P0, frames.back() == P1 exactly
  // Path energy (with options.metric_at and l2_weight). Geodesic: at the
  // starting (Arap) path, then after each iteration, non-increasing; with
  // blend_rigid it is the energy of the path with the similarity taken out.
  // Linear and Arap: one value, of the returned path.
  std::vector<double> energy;
  int iterations = 0;       // Geodesic: accepted Gauss-Newton steps
  int factorizations = 0;   // Geodesic: sparse factorisations (the preconditioner: 1)
  int cg_iterations = 0;    // Geodesic: conjugate-gradient iterations, all steps
  double edge_length_deviation_max = 0;   // see edge_length_deviation()
  double edge_length_deviation_mean = 0;
  double seconds = 0;
  // Stages: the starting path (Linear or Arap), the geodesic's preconditioner
  // (assembly and factorisation) and its Gauss-Newton steps.
  double seconds_start = 0;
  double seconds_preconditioner = 0;
  double seconds_refine = 0;
};

// Peak bytes interpolate() needs for a mesh of `vertices` vertices and
// `triangles` triangles (of the fan triangulation: a k-gon counts k - 2), an
// estimate from the sizes of its buffers. The frames themselves, (n + 2) V
// by 3 doubles, are part of it; Arap adds a bounded work space, Geodesic
// about 15 more copies of the frames (a trial path, its Gauss-Newton
// vectors, per-vertex rotations, the preconditioner's and the solver's
// buffers) and two sparse factors. Measured peak resident size: within 10 %
// (54 vertices, 5000 geodesic frames: 101.6 MiB estimated, 108.6 MiB used).
std::size_t interpolation_memory_estimate(int vertices, int triangles, const InterpolationOptions& options);

// P0  the first pose (faces and positions); P1  #V by 3 positions of the last.
// Throws Error(Mismatch) if the vertex counts differ, Error(InvalidArgument)
// for frames < 0 or when interpolation_memory_estimate() exceeds
// options.memory_limit (the message names interpolation.frames and both
// sizes in MiB), Error(Cancelled) through progress (polled between batches of
// frames in every loop over frames and in every iteration).
InterpolationResult interpolate(const SurfaceMesh& P0, const Eigen::MatrixX3d& P1,
                                const InterpolationOptions& options = {},
                                Progress* progress = nullptr);

// Path energy of frames (Kilian et al. 2007, isometric metric + lambda L2 term).
double path_energy(const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames,
                   double l2_weight = 1e-6, PathMetric metric_at = PathMetric::Midpoint);

// Edge-length deviation of a path: for every frame i (t = i / (n + 1)) and
// edge e, |l_e(P_i) - lbar_e(t)| / lbar_e(t), lbar_e(t) = (1 - t) l_e(P_0) + t
// l_e(P_n+1), the length the edge would have if lengths changed uniformly.
// For a rigid motion it is the relative change of every edge length.
struct EdgeLengthDeviation {
  double max = 0;
  double mean = 0;
};
EdgeLengthDeviation edge_length_deviation(const SurfaceMesh& mesh,
                                          const std::vector<Eigen::MatrixX3d>& frames);

}  // namespace cagex
