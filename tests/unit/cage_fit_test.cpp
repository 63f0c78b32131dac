// Cage fit (paper Eq. 3-4) and transfer: exact recovery of affine pose changes
// (MVC linear precision) and rotations (GC), identity preservation, rank
// deficiency detection, the smoothness energy, inverted-face counting.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "cagex/cage/cage_builder.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/mesh/error.h"
#include "cagex/fit/transfer.h"

namespace {

Eigen::MatrixX3d cloud(int n, double r, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-r, r);
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), 0.6 * u(rng), 0.4 * u(rng) + 0.1 * r;
  return P;
}

cagex::Cage sphere_cage(const Eigen::MatrixX3d& P, cagex::CageKind kind) {
  cagex::CageOptions opt;
  opt.kind = kind;
  return cagex::build_cage({P}, opt);
}

TEST(CageFit, MvcRecoversAnAffinePoseChangeExactly) {
  for (double scale : {1e-6, 1.0, 1e6}) {
    const Eigen::MatrixX3d S0 = cloud(800, scale, 1);
    const cagex::Cage cage = sphere_cage(S0, cagex::CageKind::Sphere42);
    const auto coords = cagex::compute_coordinates(cagex::CoordinateKind::MeanValue, S0, cage);
    Eigen::Matrix3d M;
    M << 1.2, 0.1, 0.0, -0.2, 0.9, 0.3, 0.05, 0.0, 1.1;
    const Eigen::RowVector3d t(0.3 * scale, -0.1 * scale, 0.2 * scale);
    const Eigen::MatrixX3d S1 = (S0 * M.transpose()).rowwise() + t;
    cagex::FitOptions opt;
    opt.regularizer = cagex::Regularizer::None;
    for (cagex::FitMode mode : {cagex::FitMode::Paper, cagex::FitMode::Displacement, cagex::FitMode::Full}) {
      opt.mode = mode;
      const cagex::FitResult r = cagex::fit_cage(coords, cage, S0, S1, opt);
      EXPECT_LT(r.residual_relative, 1e-8) << cagex::to_string(mode) << " at scale " << scale;
      // Transferring the fitted cage to the same points reproduces S1.
      const Eigen::MatrixX3d T1 = cagex::transfer(coords, cage, r.deformed_cage_V);
      EXPECT_LT((T1 - S1).rowwise().norm().maxCoeff() / cagex::bounding_box_diagonal(S1), 1e-7);
      EXPECT_FALSE(r.rank_deficient);
      EXPECT_EQ(r.rank, cage.num_vertices());
    }
  }
}

TEST(CageFit, RegularisedFitPreservesIdentity) {
  const Eigen::MatrixX3d S0 = cloud(600, 1.0, 2);
  const cagex::Cage cage = sphere_cage(S0, cagex::CageKind::Icosahedron);
  for (cagex::CoordinateKind kind : {cagex::CoordinateKind::MeanValue, cagex::CoordinateKind::Green}) {
    const auto coords = cagex::compute_coordinates(kind, S0, cage);
    for (cagex::Regularizer reg :
         {cagex::Regularizer::Tikhonov, cagex::Regularizer::Smoothness, cagex::Regularizer::Linear,
          cagex::Regularizer::Affine}) {
      for (cagex::FitMode mode : {cagex::FitMode::Displacement, cagex::FitMode::Full}) {
        cagex::FitOptions opt;
        opt.mode = mode;
        opt.regularizer = reg;
        const cagex::FitResult r = cagex::fit_cage(coords, cage, S0, S0, opt);
        EXPECT_LT((r.deformed_cage_V - cage.V).norm() / cagex::bounding_box_diagonal(cage.V), 1e-9)
            << cagex::to_string(kind) << " " << cagex::to_string(mode) << " " << cagex::to_string(reg);
        const Eigen::MatrixX3d T1 = cagex::transfer(coords, cage, r.deformed_cage_V);
        EXPECT_LT((T1 - S0).rowwise().norm().maxCoeff() / cagex::bounding_box_diagonal(S0), 1e-7);
      }
    }
  }
}

// The linear-map regularisers pull the cage towards the source's best linear
// map: a linear pose change about the centroid is reproduced exactly however
// strong the weight, where Tikhonov (towards the rest cage) shrinks it. Affine
// also leaves translations to the data and reproduces any affine pose change;
// Linear (the default) damps a translation like Tikhonov does.
TEST(CageFit, LinearMapRegularisersReproduceLinearPoseChanges) {
  const Eigen::MatrixX3d S0 = cloud(700, 1.0, 8);
  const cagex::Cage cage = sphere_cage(S0, cagex::CageKind::Sphere42);
  const auto coords = cagex::compute_coordinates(cagex::CoordinateKind::MeanValue, S0, cage);
  const Eigen::RowVector3d c = S0.colwise().mean();
  Eigen::Matrix3d M;
  M << 1.1, 0.2, 0.0, -0.1, 0.95, 0.25, 0.0, 0.1, 1.2;
  const Eigen::MatrixX3d S1 = ((S0.rowwise() - c) * M.transpose()).rowwise() + c;
  const Eigen::RowVector3d shift(0.2, -0.1, 0.3);
  const Eigen::MatrixX3d S1t = S1.rowwise() + shift;
  const double diag = cagex::bounding_box_diagonal(S1);
  cagex::FitOptions opt;
  opt.mode = cagex::FitMode::Displacement;
  opt.weight = 1.0;  // strong
  opt.regularizer = cagex::Regularizer::Linear;
  EXPECT_LT(cagex::fit_cage(coords, cage, S0, S1, opt).residual_relative, 1e-10);
  opt.regularizer = cagex::Regularizer::Affine;
  EXPECT_LT(cagex::fit_cage(coords, cage, S0, S1, opt).residual_relative, 1e-10);
  EXPECT_LT(cagex::fit_cage(coords, cage, S0, S1t, opt).residual_relative, 1e-10);
  opt.regularizer = cagex::Regularizer::Tikhonov;
  EXPECT_GT(cagex::fit_cage(coords, cage, S0, S1, opt).residual_relative, 1e-3);
  // Pure translation by a tenth of the diagonal, default weight.
  opt.weight = 0.1;
  const Eigen::RowVector3d t(0.1 * diag, 0, 0);
  const Eigen::MatrixX3d S2 = S0.rowwise() + t;
  std::map<cagex::Regularizer, double> moved;
  for (cagex::Regularizer reg : {cagex::Regularizer::Affine, cagex::Regularizer::Linear, cagex::Regularizer::Tikhonov}) {
    opt.regularizer = reg;
    const cagex::FitResult r = cagex::fit_cage(coords, cage, S0, S2, opt);
    const Eigen::MatrixX3d T = cagex::transfer(coords, cage, r.deformed_cage_V);
    moved[reg] = (T - S0).col(0).mean() / t.x();
    std::printf("%s: translation reproduced to %.6f\n", cagex::to_string(reg), moved[reg]);
  }
  EXPECT_NEAR(moved[cagex::Regularizer::Affine], 1.0, 1e-10);
  for (cagex::Regularizer reg : {cagex::Regularizer::Linear, cagex::Regularizer::Tikhonov}) {
    EXPECT_LT(moved[reg], 0.999);
    EXPECT_GT(moved[reg], 0.98);
  }
}

// A flat source has no best-fit linear map: the linear-map regularisers fall back
// to Tikhonov with a warning, and the fit stays finite and identity-preserving.
TEST(CageFit, LinearMapRegulariserOnAFlatSourceFallsBackToTikhonov) {
  Eigen::MatrixX3d S0 = cloud(300, 1.0, 9);
  S0.col(2).setConstant(0.1);
  const cagex::Cage cage = sphere_cage(S0, cagex::CageKind::Icosahedron);
  const auto coords = cagex::compute_coordinates(cagex::CoordinateKind::MeanValue, S0, cage);
  for (cagex::Regularizer reg : {cagex::Regularizer::Linear, cagex::Regularizer::Affine}) {
    cagex::FitOptions opt;
    opt.regularizer = reg;
    const cagex::FitResult same = cagex::fit_cage(coords, cage, S0, S0, opt);
    ASSERT_FALSE(same.warnings.empty());
    EXPECT_NE(same.warnings.front().find("flat"), std::string::npos) << same.warnings.front();
    EXPECT_LT((same.deformed_cage_V - cage.V).norm() / cagex::bounding_box_diagonal(cage.V), 1e-9);
    const cagex::FitResult moved = cagex::fit_cage(coords, cage, S0, S0 * 1.1, opt);
    EXPECT_TRUE(moved.deformed_cage_V.allFinite());
  }
}

TEST(CageFit, GreenFullFitRecoversARotation) {
  const Eigen::MatrixX3d S0 = cloud(500, 1.0, 3);
  const cagex::Cage cage = sphere_cage(S0, cagex::CageKind::Icosahedron);
  const auto coords = cagex::compute_coordinates(cagex::CoordinateKind::Green, S0, cage);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d S1 = (S0 * R.transpose()).rowwise() + Eigen::RowVector3d(0.1, 0.2, -0.3);
  cagex::FitOptions opt;
  opt.mode = cagex::FitMode::Full;
  opt.regularizer = cagex::Regularizer::None;
  const cagex::FitResult r = cagex::fit_cage(coords, cage, S0, S1, opt);
  EXPECT_LT(r.residual_relative, 1e-6);
  EXPECT_GE(r.iterations, 1);
  for (std::size_t i = 1; i < r.energy.size(); ++i) EXPECT_LE(r.energy[i], r.energy[i - 1]);
  // The paper's phi-only fit cannot reproduce the full GC map.
  opt.mode = cagex::FitMode::Paper;
  const cagex::FitResult p = cagex::fit_cage(coords, cage, S0, S1, opt);
  EXPECT_GT(p.full_map_residual_relative, r.residual_relative);
}

TEST(CageFit, RankDeficiencyIsDetected) {
  // A few points in one corner of a 162-vertex cage cannot constrain it.
  const Eigen::MatrixX3d big = cloud(400, 1.0, 4);
  const cagex::Cage cage = sphere_cage(big, cagex::CageKind::Sphere162);
  const Eigen::MatrixX3d S0 = cloud(6, 0.05, 5).rowwise() + Eigen::RowVector3d(0.3, 0.1, 0.0);
  const auto coords = cagex::compute_coordinates(cagex::CoordinateKind::MeanValue, S0, cage);
  cagex::FitOptions opt;
  opt.regularizer = cagex::Regularizer::None;
  const Eigen::MatrixX3d S1 = S0 * 1.1;
  const cagex::FitResult r = cagex::fit_cage(coords, cage, S0, S1, opt);
  EXPECT_TRUE(r.rank_deficient);
  EXPECT_LE(r.rank, 6);
  EXPECT_FALSE(r.warnings.empty());
  // Regularised, the answer is finite and close to the rest cage.
  opt.regularizer = cagex::Regularizer::Tikhonov;
  const cagex::FitResult t = cagex::fit_cage(coords, cage, S0, S1, opt);
  EXPECT_TRUE(t.deformed_cage_V.allFinite());
  EXPECT_LT(t.displacement_norm, 0.5);
}

TEST(CageFit, SmoothnessMatrixIsALaplacian) {
  const cagex::Cage cage = sphere_cage(cloud(100, 1.0, 6), cagex::CageKind::Sphere42);
  const Eigen::MatrixXd L = cagex::cage_smoothness_matrix(cage);
  EXPECT_LT((L - L.transpose()).norm(), 1e-12 * L.norm());
  EXPECT_LT((L * Eigen::VectorXd::Ones(L.rows())).norm(), 1e-12 * L.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L);
  EXPECT_GT(eig.eigenvalues()(0), -1e-12 * L.norm());
  EXPECT_GT(eig.eigenvalues()(1), 1e-9 * L.norm());  // connected: one zero eigenvalue
}

TEST(CageFit, MismatchedInputsAreErrors) {
  const Eigen::MatrixX3d S0 = cloud(50, 1.0, 7);
  const cagex::Cage cage = sphere_cage(S0, cagex::CageKind::Icosahedron);
  const auto coords = cagex::compute_coordinates(cagex::CoordinateKind::MeanValue, S0, cage);
  EXPECT_THROW(cagex::fit_cage(coords, cage, S0, S0.topRows(10)), cagex::Error);
  EXPECT_THROW(cagex::fit_cage(coords, cage, S0.topRows(10), S0.topRows(10)), cagex::Error);
}

TEST(Transfer, InvertedFacesOfPolygonMeshes) {
  cagex::SurfaceMesh quad;
  quad.V.resize(6, 3);
  quad.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0;
  quad.add_face({0, 1, 2, 3});
  quad.add_face({1, 4, 5, 2});
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.0, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  EXPECT_TRUE(cagex::inverted_faces(quad, quad.V * R.transpose()).empty());
  // Mirroring a flat sheet moves its points exactly as turning it over (a half
  // turn about the y axis) does: a rigid motion, no face is inverted. (A
  // mirrored closed mesh is inside out and counts: quality_test.cpp.)
  Eigen::MatrixX3d mirrored = quad.V;
  mirrored.col(0) *= -1.0;
  EXPECT_TRUE(cagex::inverted_faces(quad, mirrored).empty());
  Eigen::MatrixX3d fold = quad.V;
  fold(4, 0) = 0.5;  // the second quad folds back over the first
  fold(5, 0) = 0.5;
  const std::vector<int> inv = cagex::inverted_faces(quad, fold);
  ASSERT_EQ(inv.size(), 1u);
  EXPECT_EQ(inv[0], 1);
}

}  // namespace
