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
//             <p - q, X_p - X_q>^2 + lambda sum_v ||X_v||^2 (quads get a
//             diagonal edge), by Gauss-Newton over all intermediate frames
//             with backtracking, one symbolic analysis, starting from Arap.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cagex/mesh.h"
#include "cagex/progress.h"

namespace cagex {

enum class InterpolationMethod { Linear, Arap, Geodesic };
const char* to_string(InterpolationMethod method);  // "linear", "arap", "geodesic"
InterpolationMethod interpolation_method_from_string(const std::string& s);  // throws InvalidArgument

struct InterpolationOptions {
  InterpolationMethod method = InterpolationMethod::Arap;
  int frames = 3;  // n intermediate frames (>= 0)
  // Take the best similarity (rotation, uniform scale, translation; Umeyama
  // 1991) from P0 to P1 out before interpolating, and blend it back along the
  // path (rotation by slerp, scale geometrically, centroid linearly).
  bool blend_rigid = false;
  // Geodesic: lambda = l2_weight * (mean edge length of P0)^2.
  double l2_weight = 1e-3;
  int max_iterations = 20;          // Geodesic Gauss-Newton iterations
  double relative_tolerance = 1e-6; // Geodesic: stop on relative energy change
};

struct InterpolationResult {
  std::vector<Eigen::MatrixX3d> frames;  // n + 2, frames.front() == P0, frames.back() == P1 exactly
  std::vector<double> energy;  // path energy (Geodesic: initial, then per iteration; others: one value)
  int iterations = 0;
  double edge_length_deviation_max = 0;   // see edge_length_deviation()
  double edge_length_deviation_mean = 0;
  double seconds = 0;
};

// P0  the first pose (faces and positions); P1  #V by 3 positions of the last.
// Throws Error(Mismatch) if the vertex counts differ, Error(InvalidArgument)
// for frames < 0, Error(Cancelled) through progress.
InterpolationResult interpolate(const SurfaceMesh& P0, const Eigen::MatrixX3d& P1,
                                const InterpolationOptions& options = {},
                                Progress* progress = nullptr);

// Path energy of frames (Kilian et al. 2007, isometric metric + lambda L2 term).
double path_energy(const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames,
                   double l2_weight = 1e-3);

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
