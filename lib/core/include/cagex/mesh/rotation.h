// The rotation factor of the polar decomposition M = R S of a 3 by 3 matrix:
// the rotation nearest to M (Procrustes), used by the interpolation's
// per-triangle and per-vertex rotations, the fold measure and the alignment
// report.
#pragma once

#include <Eigen/Core>

namespace cagex {

struct PolarDecomposition {
  Eigen::Matrix3d R;  // orthogonal; det R = +1 unless proper was false
  Eigen::Matrix3d S;  // symmetric, M = R S (with a negative eigenvalue where M reflects and R is proper)
};

// By SVD, M = U Sigma W^T: R = U W^T and S = W Sigma W^T, with U's last
// column and sigma_3 negated where det(U W^T) < 0 and proper is true.
PolarDecomposition polar_decomposition(const Eigen::Matrix3d& M, bool proper = true);

// R of polar_decomposition(M) (det +1), faster: the scaled Newton iteration
// X <- (z X + X^-T / z) / 2, z = |det X|^(-1/3) (Higham 1986), a few 3 by 3
// inverses; the SVD for singular or reflecting M. The identity for M = 0.
Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& M);

// R of polar_decomposition(M) (det +1, the rotation maximising tr(R^T M)),
// without an SVD: Horn's quaternion form, the largest eigenvalue of its 4 x 4
// matrix by Newton's method (Theobald's QCP), also for the rank-2 matrices of
// nearly planar point sets (a surface vertex's ring, a face's neighbourhood)
// where the Newton polar iteration above falls back to the SVD; about 4x
// faster than the SVD. polar_rotation where the largest eigenvalue is close
// to another (rank below 2 or nearly, a reflection with two close singular
// values). upper_bound: a bound >= max_R tr(R^T M) (e.g. (sum w |a|^2 +
// sum w |b|^2) / 2 for M = sum w a b^T, w > 0), which saves Newton steps; 0:
// none (one found too small is ignored).
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M, double upper_bound = 0);

}  // namespace cagex
