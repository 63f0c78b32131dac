#include "cagex/mesh/rotation.h"

#include <Eigen/Dense>
#include <cmath>

namespace cagex {

PolarDecomposition polar_decomposition(const Eigen::Matrix3d& M, bool proper) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  Eigen::Vector3d sigma = svd.singularValues();
  const Eigen::Matrix3d W = svd.matrixV();
  if (proper && (U * W.transpose()).determinant() < 0) {
    U.col(2) *= -1;
    sigma(2) *= -1;
  }
  PolarDecomposition out;
  out.R = U * W.transpose();
  out.S = W * sigma.asDiagonal() * W.transpose();
  return out;
}

Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& M) {
  const double size = M.norm();
  if (!(size > 0)) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d X = M / size;
  if (X.determinant() > 1e-6) {
    for (int it = 0; it < 20; ++it) {
      const double z = std::pow(std::abs(X.determinant()), -1.0 / 3.0);
      const Eigen::Matrix3d next = 0.5 * (z * X + X.inverse().transpose() / z);
      const double change = (next - X).squaredNorm();
      X = next;
      if (change < 1e-20) return X;
    }
    if ((X.transpose() * X - Eigen::Matrix3d::Identity()).squaredNorm() < 1e-16) return X;
  }
  return polar_decomposition(M).R;
}

}  // namespace cagex
