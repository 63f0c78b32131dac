// Detail-preserving optimisation (Meng et al. Eq. 5): fixed point, monotone
// energy, curvature magnitudes restored on a noisy sphere, detail loss falls,
// open / quad / multi-component meshes, scale invariance, bad inputs.
#include "cagex/shape/detail_optimization.h"

#include <gtest/gtest.h>

#include <random>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "detail_test_meshes.h"
#include "test_support.h"

namespace cagex {
namespace {

// Explicit Laplacian smoothing, x <- x + step L x, `iterations` times: the
// stand-in for the smeared cage transfer T1.
Eigen::MatrixX3d smoothed(const SurfaceMesh& mesh, int iterations, double step = 0.5) {
  const Eigen::SparseMatrix<double> L = row_normalized_laplacian(mesh);
  Eigen::MatrixX3d X = mesh.V;
  for (int i = 0; i < iterations; ++i) X = X + step * (L * X);
  return X;
}

// Icosphere with random radial noise: detail of known magnitude.
SurfaceMesh noisy_sphere(int levels, double amplitude, unsigned seed = 3) {
  SurfaceMesh s = test::icosphere(levels);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (int v = 0; v < s.num_vertices(); ++v) s.V.row(v) *= 1.0 + u(rng);
  return s;
}

void expect_monotone(const std::vector<double>& energy) {
  ASSERT_FALSE(energy.empty());
  for (std::size_t i = 1; i < energy.size(); ++i) EXPECT_LE(energy[i], energy[i - 1]) << "iteration " << i;
}

TEST(DetailOptimization, RestPoseIsAFixedPoint) {
  for (const SurfaceMesh& mesh : {test::icosphere(2), test::quad_torus(12, 6), test::open_disc(3)}) {
    const DetailResult r = optimize_detail(mesh, mesh.V);
    EXPECT_LT((r.X - mesh.V).lpNorm<Eigen::Infinity>(), 1e-12 * bounding_box_diagonal(mesh.V));
    EXPECT_LT(r.energy.back(), 1e-20);
    EXPECT_LT(r.detail_loss_max_after, 1e-12);
  }
}

TEST(DetailOptimization, NoisySmoothedSphereGetsItsCurvatureMagnitudesBack) {
  const SurfaceMesh T0 = noisy_sphere(3, 0.03);
  const Eigen::MatrixX3d T1 = smoothed(T0, 10);
  DetailOptions options;
  options.max_iterations = 200;
  const DetailResult r = optimize_detail(T0, T1, options);
  expect_monotone(r.energy);
  EXPECT_GT(r.iterations, 1);
  // Magnitudes ||(L x)_v|| against r_v = ||(L x0)_v||.
  const Eigen::SparseMatrix<double> L = row_normalized_laplacian(T0);
  const Eigen::VectorXd r0 = (L * T0.V).rowwise().norm();
  const Eigen::VectorXd r1 = (L * T1).rowwise().norm();
  const Eigen::VectorXd rop = (L * r.X).rowwise().norm();
  const double err_before = (r1 - r0).norm() / r0.norm();
  const double err_after = (rop - r0).norm() / r0.norm();
  EXPECT_GT(err_before, 0.5);  // smoothing removed most of the detail
  EXPECT_LT(err_after, 0.1);   // optimisation brought the magnitudes back
  EXPECT_LT(r.detail_loss_mean_after, 0.2 * r.detail_loss_mean_before);
  EXPECT_LT(r.detail_loss_max_after, r.detail_loss_max_before);
  // And the shape stays near T1 (the data term): no drift or blow-up.
  EXPECT_LT((r.X - T1).rowwise().norm().maxCoeff(), 0.1 * bounding_box_diagonal(T0.V));
  // detail_loss() agrees with the result's summary.
  const Eigen::VectorXd loss = detail_loss(T0, r.X);
  EXPECT_NEAR(loss.mean(), r.detail_loss_mean_after, 1e-12);
  EXPECT_NEAR(loss.maxCoeff(), r.detail_loss_max_after, 1e-12);
}

TEST(DetailOptimization, WorksOnQuadOpenAndMultiComponentMeshes) {
  SurfaceMesh torus = test::quad_torus(24, 12);
  {
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0.0, 0.01);
    for (int v = 0; v < torus.num_vertices(); ++v) torus.V.row(v) += Eigen::RowVector3d(g(rng), g(rng), g(rng));
  }
  SurfaceMesh disc = test::open_disc(6);  // with a wavy height field
  for (int v = 0; v < disc.num_vertices(); ++v)
    disc.V(v, 2) = 0.05 * std::sin(9 * disc.V(v, 0)) * std::cos(7 * disc.V(v, 1));
  const SurfaceMesh both = test::disjoint_union(torus, disc, Eigen::RowVector3d(4, 0, 0));
  for (const SurfaceMesh* mesh : {static_cast<const SurfaceMesh*>(&torus), static_cast<const SurfaceMesh*>(&disc), &both}) {
    const Eigen::MatrixX3d T1 = smoothed(*mesh, 5);
    const DetailResult r = optimize_detail(*mesh, T1);
    expect_monotone(r.energy);
    EXPECT_LT(r.detail_loss_mean_after, 0.5 * r.detail_loss_mean_before);
    EXPECT_TRUE(r.X.allFinite());
  }
}

// set_options (another omega) refactorises on the kept analysis: the same
// result as a new optimiser, bit for bit; a bad omega is refused and leaves
// the optimiser as it was.
TEST(DetailOptimization, SetOptionsEqualsAFreshOptimiser) {
  const SurfaceMesh T0 = noisy_sphere(3, 0.03);
  const Eigen::MatrixX3d T1 = smoothed(T0, 10);
  DetailOptimizer optimizer(T0);
  const DetailResult first = optimizer.optimize(T1);
  DetailOptions o;
  o.omega = 0.4;
  optimizer.set_options(o);
  EXPECT_TRUE(optimizer.optimize(T1).X == optimize_detail(T0, T1, o).X);
  EXPECT_TRUE(optimizer.detail_loss(T1).isApprox(detail_loss(T0, T1), 1e-12));
  DetailOptions bad = o;
  bad.omega = -1;
  EXPECT_THROW(optimizer.set_options(bad), Error);
  EXPECT_EQ(optimizer.options().omega, 0.4);
  optimizer.set_options(DetailOptions{});
  EXPECT_TRUE(optimizer.optimize(T1).X == first.X);
  DetailOptions other_laplacian;
  other_laplacian.laplacian.clamp_fraction *= 2;
  EXPECT_FALSE(DetailOptimizer::reusable(DetailOptions{}, other_laplacian));
  EXPECT_THROW(optimizer.set_options(other_laplacian), Error);
}

TEST(DetailOptimization, ScaleInvariant) {
  const SurfaceMesh T0 = noisy_sphere(2, 0.03);
  const Eigen::MatrixX3d T1 = smoothed(T0, 5);
  const DetailResult ref = optimize_detail(T0, T1);
  for (double s : {1e-6, 1e6}) {
    SurfaceMesh scaled = T0;
    scaled.V *= s;
    const DetailResult r = optimize_detail(scaled, s * T1);
    EXPECT_EQ(r.iterations, ref.iterations) << "scale " << s;
    EXPECT_LT((r.X / s - ref.X).lpNorm<Eigen::Infinity>(), 1e-8) << "scale " << s;
  }
}

TEST(DetailOptimization, RejectsBadInput) {
  const SurfaceMesh T0 = test::icosphere(1);
  try {
    optimize_detail(T0, Eigen::MatrixX3d::Zero(5, 3));
    FAIL() << "no error for a vertex-count mismatch";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
  }
  DetailOptions bad;
  bad.omega = 0.0;
  try {
    optimize_detail(T0, T0.V, bad);
    FAIL() << "no error for omega = 0";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
  }
}

// Shared data: camel-reference as T0 and a smoothed camel-01 as the stand-in
// for a cage transfer of horse-01 onto the camel (the transfer smears detail).
TEST(DetailOptimizationData, CamelDetailLossFalls) {
  CAGEX_REQUIRE_SHARED(t0_path, "sumner/camel/camel-reference.obj");
  CAGEX_REQUIRE_SHARED(t1_path, "sumner/camel/camel-01.obj");
  const SurfaceMesh T0 = read_mesh(t0_path);
  SurfaceMesh posed = read_mesh(t1_path);
  posed.V = smoothed(posed, 5);
  // The smoothing was done with the posed mesh's own Laplacian: same faces as T0.
  const DetailResult r = optimize_detail(T0, posed.V);
  expect_monotone(r.energy);
  EXPECT_LT(r.detail_loss_mean_after, 0.5 * r.detail_loss_mean_before);
  EXPECT_LT(r.detail_loss_max_after, r.detail_loss_max_before);
  // Stays near the pose: well under 1 % of the diagonal on average.
  EXPECT_LT((r.X - posed.V).rowwise().norm().mean(), 0.01 * bounding_box_diagonal(T0.V));
}

}  // namespace
}  // namespace cagex
