// Alignment of the source poses onto the target (paper Sec. 3.1).
// S0 is moved into T0's principal frame by one similarity transform (rotation,
// translation, optional uniform scale), and the same transform is applied to
// S1, so that all outputs stay in T0's own frame.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "cagex/mesh/enum_names.h"
#include "cagex/mesh/progress.h"

namespace cagex {

enum class AlignMode {
  None,      // identity: the inputs already share a frame (e.g. the Sumner pairs)
  Pca,       // principal axes, signs fixed by the third moment, det = +1
  PcaFlips,  // Pca, then 180-degree flips about the chosen principal axes
  Matrix,    // an explicit 4x4 matrix given by the user
  Auto,      // the best of the identity rotation (as given, and centred on T0)
             // and the four sign variants of Pca, judged by the symmetric mean
             // closest-point distance between aligned S0 and T0 with S0 scaled
             // to T0's RMS radius for the comparison only
};
inline constexpr EnumNames<AlignMode, 5> kAlignModeNames{{{AlignMode::Auto, "auto"},
                                                          {AlignMode::Pca, "pca"},
                                                          {AlignMode::PcaFlips, "pca-flips"},
                                                          {AlignMode::Matrix, "matrix"},
                                                          {AlignMode::None, "none"}}};
const char* to_string(AlignMode mode);                     // "none", "pca", "pca-flips", "matrix", "auto"
AlignMode align_mode_from_string(const std::string& s);    // throws Error(InvalidArgument)

struct AlignOptions {
  AlignMode mode = AlignMode::Auto;
  std::array<bool, 3> flips{false, false, false};  // PcaFlips: flip about T0's principal axis 0, 1, 2
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();  // Matrix: acts on column vectors [x y z 1]
  bool scale_to_target = false;  // uniform scale so that S0's RMS radius equals T0's
};

// The principal frame of a point set: centroid, orthonormal axes (columns,
// sorted by decreasing variance, det = +1, each sign chosen so that the third
// moment of the projections is non-negative), and the standard deviations.
struct PrincipalFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d deviations = Eigen::Vector3d::Zero();
};
// P  N by 3 points (N >= 1).
PrincipalFrame principal_frame(const Eigen::MatrixX3d& P);

struct Alignment {
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  // p' = R s p + t, homogeneous
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  // For Auto: the kind of candidate that won: None (identity rotation, as
  // given or centred on T0's centroid, see translation) or Pca.
  AlignMode mode_used = AlignMode::None;
  // Auto only (-1 otherwise): symmetric mean closest-point distance between
  // aligned S0 and T0 relative to T0's bounding-box diagonal, with aligned S0
  // scaled about its centroid to T0's RMS radius, so that a larger or smaller
  // source is judged on its orientation and placement, not on its size.
  double mismatch = -1.0;
  // Auto only (-1 otherwise): the same measure for the best candidate whose
  // rotation differs from the chosen one by more than 45 degrees.
  double runner_up_mismatch = -1.0;
  // Auto only: the chosen candidate is not clearly (5 %) better than the
  // runner-up, e.g. for a shape with a symmetric PCA frame: check the aligned
  // source and override with --align / --flip.
  bool ambiguous = false;
  std::vector<std::string> warnings;  // lines a user can act on (ambiguity)
  std::string description;            // one line for logs and metrics
};

// S0  N by 3 source rest positions; T0  M by 3 target positions.
// Throws Error(InvalidArgument) for empty inputs or a singular user matrix.
Alignment compute_alignment(const Eigen::MatrixX3d& S0, const Eigen::MatrixX3d& T0,
                            const AlignOptions& options = {}, Progress* progress = nullptr);

// Rows of P (N by 3) mapped by the homogeneous transform T (affine part only).
Eigen::MatrixX3d apply_transform(const Eigen::Matrix4d& T, const Eigen::MatrixX3d& P);

// The affine map (homogeneous 4x4, last row 0 0 0 1) minimising
// sum_i |A from_i + t - to_i|^2 over the rows of from and to (N by 3 each,
// same order): the "one best-fit affine map for everything" baseline that a
// cage transfer has to beat (issue 4). Throws Error(Mismatch) for different
// row counts and Error(NumericalFailure) when from is flat (rank < 3).
Eigen::Matrix4d best_fit_affine(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to);

}  // namespace cagex
