// Cage fit (paper Eq. 3-4): the deformed cage V_C1 that best explains the
// source pose change S0 -> S1 in the least-squares sense,
//   V_C1 = argmin_V ||f(V) - P_s1||^2 + lambda^2 R(V - V_C0),
// with f(V) = A_s V for MVC / HC and f(V) = A_s V + B_s S(V) N(V) for GC.
// Solved through a factorisation (LDLT) of the small normal matrix, never an
// explicit inverse; rank deficiency of the unregularised problem is reported.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/enum_names.h"
#include "cagex/mesh/progress.h"

namespace cagex {

enum class FitMode {
  Paper,         // Eq. 4 as written: min ||A_s V - P_s1||^2 with phi only (for GC
                 // the face term is then added at transfer: not identity-preserving)
  Displacement,  // min ||A_s dV - (P_s1 - P_s0)||^2, V = V_C0 + dV: identity-preserving
                 // for every kind (for GC the face term is recomputed at transfer)
  Full,          // Gauss-Newton on the complete map f(V) (GC; equals Displacement for MVC / HC)
};
inline constexpr EnumNames<FitMode, 3> kFitModeNames{
    {{FitMode::Full, "full"}, {FitMode::Displacement, "displacement"}, {FitMode::Paper, "paper"}}};
const char* to_string(FitMode mode);                 // "paper", "displacement", "full"
FitMode fit_mode_from_string(const std::string& s);  // throws Error(InvalidArgument)

enum class Regularizer {
  None,        // plain least squares (ill-posed for cage vertices the source barely constrains)
  Tikhonov,    // lambda^2 ||dV||^2 (towards the rest cage)
  Smoothness,  // lambda^2 sum over cage edges w_ij |dV_i - dV_j|^2, clipped cotangent weights
  // lambda^2 ||dV - (M - I) V_C0||^2 (V_C0 relative to S0's centroid):
  // Tikhonov towards the rest cage under M, the linear part of the best-fit
  // affine map S0 -> S1. Cage vertices the source barely constrains follow the
  // source's overall stretch and rotation instead of staying at rest; a linear
  // pose change about the centroid is reproduced exactly. A translation is
  // damped as by Tikhonov (about 0.8 % at mu 0.1). The default. Falls back to
  // Tikhonov when S0 is flat.
  Linear,
  // The same with the mean removed, lambda^2 ||C (dV - (M - I) V_C0)||^2,
  // C = I - 1 1^T / Nc: translations are the data term's alone, so every
  // affine pose change, translation included, is reproduced exactly.
  Affine,
};
inline constexpr EnumNames<Regularizer, 5> kRegularizerNames{{{Regularizer::Linear, "linear"},
                                                             {Regularizer::Affine, "affine"},
                                                             {Regularizer::Tikhonov, "tikhonov"},
                                                             {Regularizer::Smoothness, "smoothness"},
                                                             {Regularizer::None, "none"}}};
const char* to_string(Regularizer r);  // "none", "tikhonov", "smoothness", "linear", "affine"
Regularizer regularizer_from_string(const std::string& s);  // throws Error(InvalidArgument)

struct FitOptions {
  FitMode mode = FitMode::Full;
  Regularizer regularizer = Regularizer::Linear;
  // Scale-free weight mu: lambda^2 = mu ||A_s||_F^2 / Nc for Tikhonov, Linear
  // and Affine, mu ||A_s||_F^2 / trace(L) for Smoothness (A_s = phi of the source).
  // 0 turns regularisation off.
  double weight = 0.1;
  int max_iterations = 20;     // Full (Gauss-Newton)
  double tolerance = 1e-9;     // Full: stop when the relative energy decrease is below this
};

struct FitResult {
  Eigen::MatrixX3d deformed_cage_V;  // Nc by 3, V_C1
  double lambda2 = 0.0;              // the regularisation weight actually used
  // RMS over the source points of |f(V_C1) - P_s1| (absolute units) and
  // divided by S1's bounding-box diagonal. For Paper mode with GC the residual
  // of the full GC map (what the transfer applies) is reported as well.
  double residual_rms = 0.0;
  double residual_relative = 0.0;
  double full_map_residual_relative = 0.0;
  double displacement_norm = 0.0;  // max |V_C1 - V_C0| over cage vertices / cage diagonal
  bool rank_deficient = false;     // the unregularised normal matrix is (numerically) singular
  int rank = 0;                    // numerical rank of A_s^T A_s
  int num_cage_vertices = 0;
  double rcond = 0.0;              // reciprocal condition estimate of the factorised matrix
  int iterations = 0;              // Gauss-Newton iterations (0 for the linear modes)
  std::vector<double> energy;      // Full: energy per iteration
  std::vector<std::string> warnings;
};

// coords_s0  coordinates of the source rest points P_s0 with respect to rest_cage
// S0, S1     N by 3 source rest and deformed positions (same vertex order)
// Throws Error(Mismatch) when sizes disagree, Error(NumericalFailure) when the
// factorisation fails, Error(Cancelled) through progress.
FitResult fit_cage(const CageCoordinates& coords_s0, const Cage& rest_cage,
                   const Eigen::MatrixX3d& S0, const Eigen::MatrixX3d& S1,
                   const FitOptions& options = {}, Progress* progress = nullptr);

// The same fit for many poses S1 of one source (a whole sequence): what
// depends on S0 alone (A_s^T A_s, its rank, the regulariser, the LDLT
// factorisation, the Green products A^T B and B^T B) is computed once by
// the constructor; fit() then costs one product A_s^T P_s1 (N by Nc by 3)
// and a solve (plus, for Full with Green coordinates, Gauss-Newton
// iterations of O(Nc^2 Fc) started from warm_start when given: the previous
// frame's cage). fit_cage is CageFitter(...).fit(S1). coords_s0, rest_cage
// and S0 must outlive the fitter.
class CageFitter {
 public:
  CageFitter(const CageCoordinates& coords_s0, const Cage& rest_cage, const Eigen::MatrixX3d& S0,
             const FitOptions& options = {}, Progress* progress = nullptr);
  ~CageFitter();
  CageFitter(const CageFitter&) = delete;
  CageFitter& operator=(const CageFitter&) = delete;
  // warm_start: Nc by 3 (an earlier fit's deformed_cage_V), or empty.
  FitResult fit(const Eigen::MatrixX3d& S1, const Eigen::MatrixX3d& warm_start = {},
                Progress* progress = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Nc by Nc weighted graph Laplacian of the cage edges (clipped cotangent
// weights w_ij = max(eps, (cot a + cot b) / 2), eps = 1e-3), so that
// x^T L x = sum over edges w_ij |x_i - x_j|^2.
Eigen::MatrixXd cage_smoothness_matrix(const Cage& cage);

}  // namespace cagex
