#include <gtest/gtest.h>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/rotation.h"

#include <Eigen/Geometry>
#include <random>

using cagex::SurfaceMesh;

TEST(SurfaceMesh, KeepsPolygonFacesAsGiven) {
  SurfaceMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1;
  m.add_face({0, 1, 2, 3});
  m.add_face({0, 1, 4});
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.face_size(0), 4);
  EXPECT_EQ(m.face_size(1), 3);
  EXPECT_FALSE(m.is_triangle_mesh());
  EXPECT_FALSE(m.is_quad_mesh());
  EXPECT_EQ(m.max_face_size(), 4);
  EXPECT_THROW(m.triangles(), cagex::Error);

  std::vector<int> origin;
  Eigen::MatrixX3i T = cagex::triangulate(m, &origin);
  ASSERT_EQ(T.rows(), 3);
  EXPECT_EQ(origin, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(T.row(1), Eigen::RowVector3i(0, 2, 3));
}

TEST(SurfaceMesh, TriangleRoundTrip) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  SurfaceMesh m = SurfaceMesh::from_triangles(V, F);
  EXPECT_TRUE(m.is_triangle_mesh());
  EXPECT_EQ(m.triangles(), F);
  EXPECT_NEAR(cagex::bounding_box_diagonal(m.V), std::sqrt(2.0), 1e-15);
}

// nearest_rotation (closed form, the refinement's local step and the fold
// test) is the proper polar decomposition's R: on general matrices, on
// rank-2 ones (the moments of a nearly planar vertex ring), on reflections
// and on rank 1 and 0 (where it falls back).
TEST(Rotation, NearestRotationIsThePolarDecompositionsRotation) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  auto random_matrix = [&] {
    Eigen::Matrix3d M;
    for (int i = 0; i < 9; ++i) M(i) = g(rng);
    return M;
  };
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Matrix3d M = random_matrix();
    if (trial % 3 == 1) {  // rank 2: points in a plane
      const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      M = M * (Eigen::Matrix3d::Identity() - n * n.transpose());
    } else if (trial % 3 == 2) {  // nearly planar, and reflecting half the time
      M.col(2) *= 1e-4;
      if (trial % 2) M.col(0) *= -1;
    }
    const Eigen::Matrix3d R = cagex::nearest_rotation(M), P = cagex::polar_decomposition(M).R;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-9) << trial;
    EXPECT_LE((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-9) << trial;
    EXPECT_LE((R - P).norm(), 1e-7) << trial << "\n" << M;
  }
  // The ARAP caller's path: M = sum w a b^T from point pairs, with its bound
  // (sum w |a|^2 + sum w |b|^2) / 2; and a bound that is too small.
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    double sq = 0;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(g(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized()).matrix();
    for (int k = 0; k < 6; ++k) {
      const double w = 0.1 + std::abs(g(rng));
      const Eigen::Vector3d b(g(rng), g(rng), 0.05 * g(rng)), a = turn * b + 0.2 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      M += w * a * b.transpose();
      sq += w * (a.squaredNorm() + b.squaredNorm());
    }
    const Eigen::Matrix3d P = cagex::polar_decomposition(M).R;
    EXPECT_LE((cagex::nearest_rotation(M, 0.5 * sq) - P).norm(), 1e-7) << trial;
    EXPECT_LE((cagex::nearest_rotation(M, 1e-3 * M.norm()) - P).norm(), 1e-7) << trial;
  }
  // Nearly collinear (s2 / s1 = 1e-6) and a reflection with s2 ~ s3: the
  // maximum of tr(R^T M) is reached (there R itself is barely determined).
  const Eigen::Matrix3d U = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix(),
                        V = Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-2, 1, 0.5).normalized()).matrix();
  for (const Eigen::Vector3d& s : {Eigen::Vector3d(1, 1e-6, 0), Eigen::Vector3d(1, 0.5, 0.5 - 1e-7)})
    for (const double flip : {1.0, -1.0}) {
      const Eigen::Matrix3d M = U * Eigen::Vector3d(s(0), s(1), flip * s(2)).asDiagonal() * V.transpose();
      const Eigen::Matrix3d R = cagex::nearest_rotation(M), P = cagex::polar_decomposition(M).R;
      EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
      EXPECT_NEAR((R.transpose() * M).trace(), (P.transpose() * M).trace(), 1e-9) << s.transpose() << " " << flip;
    }
  const Eigen::Vector3d a(1, 2, 3), b(0.5, -1, 2);
  const Eigen::Matrix3d rank1 = a * b.transpose();
  const Eigen::Matrix3d R1 = cagex::nearest_rotation(rank1);
  EXPECT_NEAR(R1.determinant(), 1.0, 1e-9);
  EXPECT_NEAR((R1.transpose() * rank1).trace(), a.norm() * b.norm(), 1e-9);  // the maximum, a |a| |b|
  EXPECT_TRUE(cagex::nearest_rotation(Eigen::Matrix3d::Zero()).isIdentity());
  const Eigen::Matrix3d tiny = 1e-60 * random_matrix();  // no under- or overflow at extreme scales
  EXPECT_LE((cagex::nearest_rotation(tiny) - cagex::polar_decomposition(tiny).R).norm(), 1e-7);
  const Eigen::Matrix3d huge = 1e60 * random_matrix();
  EXPECT_LE((cagex::nearest_rotation(huge) - cagex::polar_decomposition(huge).R).norm(), 1e-7);
}
