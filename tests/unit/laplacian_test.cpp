// Laplacians of cagex_detail: null space, symmetry, row normalisation, linear
// precision on planar meshes, normal direction on the sphere, scale invariance.
#include "cagex/shape/laplacian.h"

#include <gtest/gtest.h>

#include <random>

#include "detail_test_meshes.h"

namespace cagex {
namespace {

std::vector<std::pair<std::string, SurfaceMesh>> test_meshes() {
  std::vector<std::pair<std::string, SurfaceMesh>> meshes;
  meshes.emplace_back("icosphere", test::icosphere(2));
  meshes.emplace_back("quad torus", test::quad_torus(16, 8));
  meshes.emplace_back("jittered quad grid", test::quad_grid(6, 5, 0.25));
  meshes.emplace_back("open disc", test::open_disc(4));
  meshes.emplace_back("two components", test::disjoint_union(test::icosphere(1), test::quad_torus(8, 6),
                                                              Eigen::RowVector3d(3, 0, 0)));
  // Mixed: a quad grid with one row of cells split into triangles.
  SurfaceMesh mixed = test::quad_grid(4, 2);
  SurfaceMesh m2;
  m2.V = mixed.V;
  for (int f = 0; f < mixed.num_faces(); ++f) {
    const FaceRef q = mixed.face(f);
    if (f < 4) {
      m2.add_face({q[0], q[1], q[2]});
      m2.add_face({q[0], q[2], q[3]});
    } else {
      m2.add_face({q[0], q[1], q[2], q[3]});
    }
  }
  meshes.emplace_back("mixed tri/quad", m2);
  return meshes;
}

TEST(Laplacian, StiffnessIsSymmetricWithConstantsInTheNullSpace) {
  for (const auto& [name, mesh] : test_meshes()) {
    SCOPED_TRACE(name);
    const Eigen::SparseMatrix<double> S = stiffness_matrix(mesh);
    const Eigen::SparseMatrix<double> St = S.transpose();
    EXPECT_LT((S - St).norm(), 1e-12 * S.norm());
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(mesh.num_vertices());
    EXPECT_LT((S * ones).lpNorm<Eigen::Infinity>(), 1e-12 * S.norm());
    // Positive semi-definite: x^T S x >= 0 for random x.
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd x(mesh.num_vertices());
      for (int i = 0; i < x.size(); ++i) x(i) = g(rng);
      EXPECT_GE(x.dot(S * x), -1e-12 * S.norm() * x.squaredNorm());
    }
  }
}

TEST(Laplacian, RowNormalisedRowsAreConvexCombinations) {
  for (const auto& [name, mesh] : test_meshes()) {
    SCOPED_TRACE(name);
    const Eigen::SparseMatrix<double, Eigen::RowMajor> L = row_normalized_laplacian(mesh);
    ASSERT_EQ(L.rows(), mesh.num_vertices());
    for (int v = 0; v < L.rows(); ++v) {
      double sum = 0, diag = 0;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(L, v); it; ++it) {
        if (it.col() == v) diag = it.value();
        else EXPECT_GT(it.value(), 0.0) << "vertex " << v;
        sum += it.value();
      }
      EXPECT_DOUBLE_EQ(diag, -1.0) << "vertex " << v;
      EXPECT_NEAR(sum, 0.0, 1e-12) << "vertex " << v;
    }
  }
}

TEST(Laplacian, LinearPrecisionOnPlanarMeshes) {
  // Cotangent weights (and Bunge et al.'s polygon weights, whose virtual
  // vertices stay in the plane) reproduce linear functions at interior vertices.
  for (const SurfaceMesh& mesh : {test::quad_grid(6, 5, 0.25), test::open_disc(4),
                                  test::triangulated(test::quad_grid(5, 5, 0.2, 3))}) {
    const Eigen::SparseMatrix<double> S = stiffness_matrix(mesh);
    const Eigen::VectorXd f = 2.0 * mesh.V.col(0) - 3.0 * mesh.V.col(1) + Eigen::VectorXd::Constant(mesh.num_vertices(), 0.5);
    const Eigen::VectorXd Sf = S * f;
    // Boundary vertices: those on a boundary edge.
    std::map<std::pair<int, int>, int> edge_count;
    for (int fi = 0; fi < mesh.num_faces(); ++fi) {
      const FaceRef face = mesh.face(fi);
      for (int i = 0; i < face.size; ++i) ++edge_count[std::minmax(face[i], face[(i + 1) % face.size])];
    }
    std::vector<char> boundary(mesh.num_vertices(), 0);
    for (const auto& [e, c] : edge_count)
      if (c == 1) boundary[e.first] = boundary[e.second] = 1;
    int interior = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (boundary[v]) continue;
      ++interior;
      EXPECT_NEAR(Sf(v), 0.0, 1e-10) << "vertex " << v;
    }
    EXPECT_GT(interior, 0);
  }
}

TEST(Laplacian, PointsAlongTheNormalOnTheSphere) {
  const SurfaceMesh sphere = test::icosphere(3);
  const Eigen::SparseMatrix<double> L = row_normalized_laplacian(sphere);
  const Eigen::MatrixX3d LX = L * sphere.V;
  const Eigen::MatrixX3d N = vertex_normals(sphere, sphere.V);
  for (int v = 0; v < sphere.num_vertices(); ++v) {
    // Unit sphere: the outward normal is the position; L x points inwards.
    EXPECT_NEAR(N.row(v).dot(sphere.V.row(v)), 1.0, 1e-3);
    EXPECT_LT(LX.row(v).normalized().dot(N.row(v)), -0.999) << "vertex " << v;
  }
}

TEST(Laplacian, ScaleInvariant) {
  for (const auto& [name, mesh] : test_meshes()) {
    SCOPED_TRACE(name);
    const Eigen::SparseMatrix<double> L = row_normalized_laplacian(mesh);
    for (double s : {1e-6, 1e6}) {
      SurfaceMesh scaled = mesh;
      scaled.V *= s;
      const Eigen::SparseMatrix<double> Ls = row_normalized_laplacian(scaled);
      EXPECT_LT((L - Ls).norm(), 1e-7 * L.norm()) << "scale " << s;
    }
  }
}

TEST(Laplacian, PolygonLaplacianOfASquareMatchesItsCentroidFan) {
  // A planar square: the virtual vertex is the centroid (weights 1/4), so S is
  // P^T S_fan P of the 4-triangle fan with the centre eliminated by P.
  SurfaceMesh quad;
  quad.V.resize(4, 3);
  quad.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  quad.add_face({0, 1, 2, 3});
  const Eigen::MatrixXd S = Eigen::MatrixXd(stiffness_matrix(quad));
  // Fan of right isosceles triangles: each has cot 0 at the centre and cot 1
  // at the two corners, so S_fan couples corner-corner edges with weight 0 and
  // corner-centre edges with weight 1 (two halves of cot 1).
  Eigen::MatrixXd Sfan = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 4; ++i) {
    Sfan(i, 4) = Sfan(4, i) = -1.0;
    Sfan(i, i) += 1.0;
    Sfan(4, 4) += 1.0;
  }
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(5, 4);
  P.topRows(4).setIdentity();
  P.row(4).setConstant(0.25);
  EXPECT_LT((S - P.transpose() * Sfan * P).norm(), 1e-12);
}

TEST(Laplacian, EdgesOfPolygonsWithDiagonals) {
  const SurfaceMesh grid = test::quad_grid(3, 2);
  EXPECT_EQ(mesh_edges(grid).rows(), 3 * 3 + 4 * 2);  // horizontal + vertical
  EXPECT_EQ(mesh_edges(grid, true).rows(), 3 * 3 + 4 * 2 + 6);  // one diagonal per quad
}

}  // namespace
}  // namespace cagex

namespace cagex {
namespace {
// Issue 19: the polygon Laplacian is dense per face (Bunge et al.'s virtual
// vertex couples every pair of corners): a 20000-gon cap needed 4e8 entries
// and an n^3 product. Past 256 corners the fan's boundary edges alone are
// kept: still symmetric, constants in the null space, positive semidefinite,
// and sparse. Below it the exact operator is unchanged.
TEST(Laplacian, HugePolygonsGetASparseOperator) {
  for (int n : {200, 5000}) {
    SCOPED_TRACE(n);
    const SurfaceMesh cyl = test::capped_cylinder(n);
    const Eigen::SparseMatrix<double> S = stiffness_matrix(cyl, cyl.V);
    const Eigen::SparseMatrix<double> St = S.transpose();
    EXPECT_LT((S - St).norm(), 1e-9 * S.norm());
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(cyl.num_vertices());
    EXPECT_LT((S * ones).norm(), 1e-9 * S.norm());
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd x(cyl.num_vertices());
      for (int i = 0; i < x.size(); ++i) x(i) = g(rng);
      EXPECT_GE(x.dot(S * x), -1e-9 * S.norm() * x.squaredNorm());
    }
    if (n > 256) {
      EXPECT_LT(S.nonZeros(), 12 * cyl.num_vertices());  // no n^2 block per cap
    } else {
      EXPECT_GT(S.nonZeros(), n * n);  // the exact, dense caps
    }
  }
}
}  // namespace
}  // namespace cagex
