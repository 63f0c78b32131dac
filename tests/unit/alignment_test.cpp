// Alignment (paper Sec. 3.1): PCA frames with third-moment signs bring a model
// under a rigid motion and scale back onto itself; aligned inputs stay put.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "cagex/alignment.h"
#include "cagex/error.h"
#include "cagex/mesh.h"

namespace {

// An asymmetric cloud: distinct variances per axis and a skewed distribution
// along each axis, so the PCA frame and its signs are well defined.
Eigen::MatrixX3d asymmetric_cloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::exponential_distribution<double> ex(1.0);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << 4.0 * ex(rng), 2.0 * ex(rng) + 0.3 * nd(rng), 0.7 * ex(rng);
  return P;
}

Eigen::Matrix3d random_rotation(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::Quaterniond q(nd(rng), nd(rng), nd(rng), nd(rng));
  return q.normalized().toRotationMatrix();
}

class AlignmentRoundTrip : public ::testing::TestWithParam<double> {};

TEST_P(AlignmentRoundTrip, RigidMotionAndScaleAreUndone) {
  const double scale = GetParam();
  const Eigen::MatrixX3d T = asymmetric_cloud(3000, 7) * scale;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::Matrix3d R = random_rotation(seed);
    const Eigen::RowVector3d t = Eigen::RowVector3d(3.0, -2.0, 5.0) * scale * seed;
    const double s = 0.3 + 0.4 * seed;
    const Eigen::MatrixX3d S = ((T * R.transpose()) * s).rowwise() + t;
    for (cagex::AlignMode mode : {cagex::AlignMode::Pca, cagex::AlignMode::Auto}) {
      cagex::AlignOptions opt;
      opt.mode = mode;
      opt.scale_to_target = true;
      const cagex::Alignment a = cagex::compute_alignment(S, T, opt);
      const Eigen::MatrixX3d back = cagex::apply_transform(a.transform, S);
      const double err = (back - T).rowwise().norm().maxCoeff() / cagex::bounding_box_diagonal(T);
      EXPECT_LT(err, 1e-9) << "seed " << seed << " mode " << cagex::to_string(mode);
      EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);
      EXPECT_NEAR(a.scale, 1.0 / s, 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scales, AlignmentRoundTrip, ::testing::Values(1e-6, 1.0, 1e6));

TEST(Alignment, AlignedInputsStayPut) {
  const Eigen::MatrixX3d T = asymmetric_cloud(2000, 3);
  for (cagex::AlignMode mode : {cagex::AlignMode::None, cagex::AlignMode::Pca, cagex::AlignMode::Auto}) {
    cagex::AlignOptions opt;
    opt.mode = mode;
    const cagex::Alignment a = cagex::compute_alignment(T, T, opt);
    EXPECT_LT((a.transform - Eigen::Matrix4d::Identity()).norm(), 1e-9) << cagex::to_string(mode);
  }
}

TEST(Alignment, FlipsAreProperRotationsAboutPrincipalAxes) {
  const Eigen::MatrixX3d T = asymmetric_cloud(2000, 4);
  cagex::AlignOptions opt;
  opt.mode = cagex::AlignMode::PcaFlips;
  opt.flips = {true, false, false};
  const cagex::Alignment a = cagex::compute_alignment(T, T, opt);
  EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);
  // A half turn about the first principal axis: that axis is fixed, the
  // others reversed.
  const cagex::PrincipalFrame f = cagex::principal_frame(T);
  EXPECT_LT((a.rotation * f.axes.col(0) - f.axes.col(0)).norm(), 1e-9);
  EXPECT_LT((a.rotation * f.axes.col(1) + f.axes.col(1)).norm(), 1e-9);
  // The centroid stays.
  EXPECT_LT((cagex::apply_transform(a.transform, T).colwise().mean() - T.colwise().mean()).norm(), 1e-9);
}

TEST(Alignment, ExplicitMatrixIsUsedAsGiven) {
  const Eigen::MatrixX3d T = asymmetric_cloud(100, 5);
  cagex::AlignOptions opt;
  opt.mode = cagex::AlignMode::Matrix;
  opt.matrix.setIdentity();
  opt.matrix.topLeftCorner<3, 3>() = 2.0 * random_rotation(9);
  opt.matrix.topRightCorner<3, 1>() << 1, 2, 3;
  const cagex::Alignment a = cagex::compute_alignment(T, T, opt);
  EXPECT_LT((a.transform - opt.matrix).norm(), 1e-12);
  EXPECT_NEAR(a.scale, 2.0, 1e-12);
  opt.matrix.topLeftCorner<3, 3>().setZero();
  EXPECT_THROW(cagex::compute_alignment(T, T, opt), cagex::Error);
}

TEST(Alignment, ThirdMomentFixesSigns) {
  const Eigen::MatrixX3d T = asymmetric_cloud(4000, 11);
  const cagex::PrincipalFrame f = cagex::principal_frame(T);
  const Eigen::MatrixX3d Q = T.rowwise() - f.centroid.transpose();
  for (int k = 0; k < 2; ++k) EXPECT_GE((Q * f.axes.col(k)).array().cube().sum(), 0.0);
  EXPECT_NEAR(f.axes.determinant(), 1.0, 1e-12);
  EXPECT_GE(f.deviations(0), f.deviations(1));
  EXPECT_GE(f.deviations(1), f.deviations(2));
}

TEST(Alignment, EmptyInputIsAnError) {
  EXPECT_THROW(cagex::compute_alignment(Eigen::MatrixX3d(0, 3), asymmetric_cloud(10, 1)), cagex::Error);
}

}  // namespace

namespace {

// The best-fit affine baseline (issue 4's table): an exact affine image is
// recovered to rounding, the least-squares answer is the projection for noisy
// data (residual orthogonal to [P 1]), and flat or mismatched inputs fail.
TEST(BestFitAffine, RecoversAnExactAffineMap) {
  const Eigen::MatrixX3d P = asymmetric_cloud(500, 3);
  Eigen::Matrix3d A;
  A << 1.3, 0.2, -0.4, 0.1, 0.7, 0.5, -0.2, 0.3, 2.1;
  const Eigen::RowVector3d t(5.0, -2.0, 0.25);
  const Eigen::MatrixX3d Q = (P * A.transpose()).rowwise() + t;
  const Eigen::Matrix4d T = cagex::best_fit_affine(P, Q);
  EXPECT_LT((T.topLeftCorner<3, 3>() - A).norm(), 1e-12);
  EXPECT_LT((T.topRightCorner<3, 1>() - t.transpose()).norm(), 1e-11);
  EXPECT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(BestFitAffine, ResidualIsOrthogonalToTheAffineFunctions) {
  const Eigen::MatrixX3d P = asymmetric_cloud(400, 4), Q = asymmetric_cloud(400, 5);
  const Eigen::MatrixX3d R = cagex::apply_transform(cagex::best_fit_affine(P, Q), P) - Q;
  Eigen::MatrixXd X(P.rows(), 4);
  X << P, Eigen::VectorXd::Ones(P.rows());
  EXPECT_LT((X.transpose() * R).cwiseAbs().maxCoeff(), 1e-9 * Q.cwiseAbs().maxCoeff() * P.rows());
}

TEST(BestFitAffine, FlatOrMismatchedInputIsAnError) {
  Eigen::MatrixX3d flat = asymmetric_cloud(50, 6);
  flat.col(2).setConstant(1.0);
  EXPECT_THROW(cagex::best_fit_affine(flat, flat), cagex::Error);
  const Eigen::MatrixX3d P = asymmetric_cloud(50, 7);
  EXPECT_THROW(cagex::best_fit_affine(P, P.topRows(40)), cagex::Error);
}

}  // namespace
