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

// Horn's quaternion form (1987): tr(R(q)^T C) = q^T N q for a unit
// quaternion q = (w, x, y, z), N the symmetric traceless 4 x 4 matrix below,
// so the maximiser is N's eigenvector of the largest eigenvalue. That
// eigenvalue is the largest root of det(N - l I) = l^4 + c2 l^2 + c1 l + c0
// with c2 = -2 |C|_F^2, c1 = -8 det C, c0 = det N, found by Newton's method
// from above (sqrt(3) |C|_F bounds every root; upper_bound, when given and
// smaller, starts it closer), as Theobald's QCP does
// (2005); the eigenvector is orthogonal to the rows of N - l I, the
// generalised cross product of three of them (the largest of the four
// choices). R(q) is orthonormal with det +1 by construction. Where the
// largest root is close to another one (C of rank below 2 or nearly, a
// reflection with two close singular values), polar_rotation.
// C is scaled to |C|_F = 1 first (the quartic's c0 is of degree 4 in C:
// no under- or overflow at any scale).
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M, double upper_bound) {
  const double size = M.norm();
  if (!(size > 0) || !std::isfinite(size)) return polar_rotation(M);
  const Eigen::Matrix3d C = M / size;
  upper_bound /= size;
  const double norm2 = 1.0;
  Eigen::Matrix4d N;
  N(0, 0) = C(0, 0) + C(1, 1) + C(2, 2);
  N(1, 1) = C(0, 0) - C(1, 1) - C(2, 2);
  N(2, 2) = -C(0, 0) + C(1, 1) - C(2, 2);
  N(3, 3) = -C(0, 0) - C(1, 1) + C(2, 2);
  N(0, 1) = N(1, 0) = C(2, 1) - C(1, 2);
  N(0, 2) = N(2, 0) = C(0, 2) - C(2, 0);
  N(0, 3) = N(3, 0) = C(1, 0) - C(0, 1);
  N(1, 2) = N(2, 1) = C(0, 1) + C(1, 0);
  N(1, 3) = N(3, 1) = C(0, 2) + C(2, 0);
  N(2, 3) = N(3, 2) = C(1, 2) + C(2, 1);
  const double c2 = -2.0 * norm2, c1 = -8.0 * C.determinant(), c0 = N.determinant();
  auto poly = [&](double l) { return ((l * l + c2) * l + c1) * l + c0; };
  auto slope = [&](double l) { return (4.0 * l * l + 2.0 * c2) * l + c1; };
  double l = std::sqrt(3.0 * norm2);
  // The caller's bound is taken only where no root lies above it: p and its
  // derivatives all >= 0 there (Budan-Fourier: no sign change, no root
  // beyond). A bound below the largest root would end at a smaller one.
  if (upper_bound > 0 && upper_bound < l && poly(upper_bound) >= 0 && slope(upper_bound) >= 0 &&
      6.0 * upper_bound * upper_bound + c2 >= 0)
    l = upper_bound;
  for (int it = 0; it < 50; ++it) {
    const double p = poly(l), dp = slope(l);
    if (!(dp > 0)) break;
    const double step = p / dp;
    l -= step;
    if (std::abs(step) <= 1e-13 * l) break;
  }
  Eigen::Matrix4d A = N;
  A.diagonal().array() -= l;
  // The vector orthogonal to rows a, b, c (the cofactors of the fourth row).
  auto cross4 = [&](int a, int b, int c) {
    const Eigen::Vector4d u = A.row(a), v = A.row(b), w = A.row(c);
    auto det3 = [&](int i, int j, int k) {
      return u(i) * (v(j) * w(k) - v(k) * w(j)) - u(j) * (v(i) * w(k) - v(k) * w(i)) +
             u(k) * (v(i) * w(j) - v(j) * w(i));
    };
    return Eigen::Vector4d(det3(1, 2, 3), -det3(0, 2, 3), det3(0, 1, 3), -det3(0, 1, 2));
  };
  Eigen::Vector4d q = cross4(1, 2, 3);
  for (const Eigen::Vector4d& other : {cross4(0, 2, 3), cross4(0, 1, 3), cross4(0, 1, 2)})
    if (other.squaredNorm() > q.squaredNorm()) q = other;
  // |q| is about the product of the gaps from the largest eigenvalue to the
  // other three (8 s1 s2 (s1 + s2) for rank 2, |C| = 1): below 1e-3 (s2 / s1
  // under about 2e-4, or a reflection with s2 close to s3) the eigenvector
  // loses digits as (|C| / gap)^2, and the SVD decides.
  const double qn = q.norm();  // |C| = 1
  if (!(qn > 1e-3) || !std::isfinite(qn)) return polar_rotation(M);
  q /= qn;
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix3d R;
  R << w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z;
  return R;
}

}  // namespace cagex
