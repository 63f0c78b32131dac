// Alignment (paper Sec. 3.1): PCA frames with third-moment signs bring a model
// under a rigid motion and scale back onto itself; aligned inputs stay put;
// Auto judges its candidates alike (centred, at T0's size) and says when the
// choice is ambiguous.
#include "cagex/fit/alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/mesh_io.h"
#include "test_support.h"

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
      if (mode == cagex::AlignMode::Auto) {
        EXPECT_FALSE(a.ambiguous) << "seed " << seed << ": " << a.description;
        EXPECT_TRUE(a.warnings.empty());
        EXPECT_GT(a.runner_up_mismatch, a.mismatch / 0.95);
      }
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

// Three equal arms 120 degrees apart in the x-y plane: the in-plane covariance
// is isotropic, so the PCA frame's in-plane axes are set by rounding and
// differ between a model and its moved copy.
Eigen::MatrixX3d three_armed_star(int per_arm) {
  Eigen::MatrixX3d P(3 * per_arm, 3);
  for (int arm = 0; arm < 3; ++arm) {
    const double a = 2.0 * M_PI * arm / 3.0;
    for (int i = 0; i < per_arm; ++i) {
      const double r = 2.0 * (i + 0.5) / per_arm;
      P.row(arm * per_arm + i) << r * std::cos(a), r * std::sin(a), 0.3 * std::sin(7.0 * r);
    }
  }
  return P;
}

double rotation_angle_degrees(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

// A source in another frame (moved by several diagonals) and 1.5x larger than
// the target, otherwise the same: the identity rotation, centred on T0, fits
// exactly and must win. Judging the identity uncentred (as the PCA frames are
// not) turned such sources by 130-180 degrees.
TEST(AlignmentAuto, MovedAndLargerCopyKeepsTheIdentityRotation) {
  const Eigen::MatrixX3d T = three_armed_star(400);
  const double d = cagex::bounding_box_diagonal(T);
  for (int k = 1; k <= 8; ++k) {
    const Eigen::RowVector3d t = Eigen::RowVector3d(3.0 * k, 1.0 - 2.0 * k, 1.5 * k) * d;
    const Eigen::MatrixX3d S = (1.5 * T).rowwise() + t;
    for (bool scale : {false, true}) {
      cagex::AlignOptions opt;
      opt.scale_to_target = scale;
      const cagex::Alignment a = cagex::compute_alignment(S, T, opt);
      EXPECT_LT((a.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-9)
          << "k " << k << ": " << a.description;
      EXPECT_EQ(a.mode_used, cagex::AlignMode::None);
      EXPECT_LT(a.mismatch, 1e-9);
      // The user's scale choice is kept; the centroids meet either way.
      EXPECT_NEAR(a.scale, scale ? 1.0 / 1.5 : 1.0, 1e-9);
      const Eigen::MatrixX3d back = cagex::apply_transform(a.transform, S);
      EXPECT_LT((back.colwise().mean() - T.colwise().mean()).norm(), 1e-9 * d);
      if (scale) {
        EXPECT_LT((back - T).rowwise().norm().maxCoeff(), 1e-9 * d);
      }
    }
  }
}

// Sumner's horse gallop (the horse mesh, about 1.5x larger and elsewhere)
// onto the camel: the frames are roughly aligned, so the rotation is small
// (it was 179 degrees, legs up).
TEST(AlignmentAuto, HorseGallopOntoCamelIsNotTurnedOver) {
  CAGEX_REQUIRE_SHARED(horse_path, "horse-gallop/horse-gallop-0001.obj");
  CAGEX_REQUIRE_SHARED(camel_path, "sumner/camel/camel-reference.obj");
  const cagex::SurfaceMesh S0 = cagex::read_mesh(horse_path), T0 = cagex::read_mesh(camel_path);
  const cagex::Alignment a = cagex::compute_alignment(S0.V, T0.V);
  EXPECT_LT(rotation_angle_degrees(a.rotation), 20.0) << a.description;
  EXPECT_FALSE(a.ambiguous) << a.description;
}

// A regular grid of points, spacing about h, on the surface of a 4 x 2 x 1
// box centred at the origin: symmetric under the half turns about the axes.
Eigen::MatrixX3d box_surface_grid(double h) {
  const Eigen::Vector3d half(2.0, 1.0, 0.5);
  std::vector<Eigen::Vector3d> P;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = static_cast<int>(std::lround(2.0 * half(u) / h)),
              nv = static_cast<int>(std::lround(2.0 * half(v) / h));
    for (double side : {-1.0, 1.0})
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
          Eigen::Vector3d p;
          p(axis) = side * half(axis);
          p(u) = half(u) * (2.0 * i / nu - 1.0);
          p(v) = half(v) * (2.0 * j / nv - 1.0);
          P.push_back(p);
        }
  }
  Eigen::MatrixX3d M(static_cast<Eigen::Index>(P.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) M.row(static_cast<Eigen::Index>(i)) = P[i].transpose();
  return M;
}

// Every half turn about a principal axis maps a box onto itself, so for a
// rotated box sampled otherwise the four PCA candidates fit equally well: the
// choice is ambiguous, and the user gets one line saying how to override it.
TEST(AlignmentAuto, SymmetricBoxIsReportedAmbiguous) {
  const Eigen::MatrixX3d T = box_surface_grid(0.25);
  const Eigen::MatrixX3d S = (box_surface_grid(0.2) * random_rotation(3).transpose()).rowwise() +
                             Eigen::RowVector3d(1, 2, 3);
  const cagex::Alignment a = cagex::compute_alignment(S, T);
  EXPECT_TRUE(a.ambiguous) << a.description;
  EXPECT_EQ(a.mode_used, cagex::AlignMode::Pca);
  EXPECT_LT(a.mismatch, 0.03);
  EXPECT_GE(a.runner_up_mismatch, 0.0);
  EXPECT_LT(a.runner_up_mismatch, a.mismatch / 0.95);
  ASSERT_EQ(a.warnings.size(), 1u);
  EXPECT_NE(a.warnings[0].find("ambiguous"), std::string::npos) << a.warnings[0];
  EXPECT_NE(a.warnings[0].find("--flip"), std::string::npos) << a.warnings[0];
  EXPECT_NE(a.description.find("ambiguous"), std::string::npos) << a.description;
  // The user's explicit choices are not second-guessed.
  for (cagex::AlignMode mode :
       {cagex::AlignMode::None, cagex::AlignMode::Pca, cagex::AlignMode::PcaFlips}) {
    cagex::AlignOptions opt;
    opt.mode = mode;
    const cagex::Alignment b = cagex::compute_alignment(S, T, opt);
    EXPECT_FALSE(b.ambiguous);
    EXPECT_TRUE(b.warnings.empty());
    EXPECT_EQ(b.mismatch, -1.0);
  }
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
