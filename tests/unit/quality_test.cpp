// Quality measures against analytic answers: sphere curvature (Meyer et al.
// 2003), distortion of known linear maps, error to a translated reference.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "cagex/curvature.h"
#include "cagex/distortion.h"
#include "cagex/error.h"
#include "cagex/quality.h"
#include "test_meshes.h"

namespace {

using cagex::SurfaceMesh;

using cagex::test::icosphere;
using cagex::test::moved;
using cagex::test::quad_grid;

class SphereCurvature : public ::testing::TestWithParam<double> {};

TEST_P(SphereCurvature, MeanIsOneOverRadiusGaussianOneOverRadiusSquared) {
  const double r = GetParam();
  const SurfaceMesh s = icosphere(4, r);
  const cagex::VertexCurvature c = cagex::vertex_curvature(s);
  for (int v = 0; v < s.num_vertices(); ++v) {
    ASSERT_FALSE(c.boundary[v]);
    EXPECT_NEAR(c.mean[v] * r, 1.0, 0.02) << "vertex " << v;
    EXPECT_NEAR(c.gaussian[v] * r * r, 1.0, 0.02) << "vertex " << v;
  }
  // Gauss-Bonnet: sum K A = 4 pi exactly for the angle deficit (closed, genus 0).
  EXPECT_NEAR(c.gaussian.dot(c.area), 4.0 * M_PI, 1e-9);
  EXPECT_NEAR(c.area.sum(), 4.0 * M_PI * r * r, 0.01 * 4.0 * M_PI * r * r);
}

INSTANTIATE_TEST_SUITE_P(Scales, SphereCurvature, ::testing::Values(1.0, 2.5, 1e-6, 1e6));

TEST(Curvature, InwardFacesFlipMeanSignButNotGaussian) {
  SurfaceMesh s = icosphere(3, 1.0);
  SurfaceMesh flipped;
  flipped.V = s.V;
  for (int f = 0; f < s.num_faces(); ++f) {
    const cagex::FaceRef r = s.face(f);
    flipped.add_face({r[0], r[2], r[1]});
  }
  const auto a = cagex::vertex_curvature(s), b = cagex::vertex_curvature(flipped);
  EXPECT_LT((a.mean + b.mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.gaussian - b.gaussian).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Curvature, FlatQuadGridIsZeroInsideAndBoundaryFlagged) {
  const SurfaceMesh g = quad_grid(6);
  const auto c = cagex::vertex_curvature(g);
  ASSERT_EQ(c.mean.size(), g.num_vertices());
  int boundary = 0;
  for (int v = 0; v < g.num_vertices(); ++v) {
    boundary += c.boundary[v];
    EXPECT_NEAR(c.mean[v], 0.0, 1e-9);
    EXPECT_NEAR(c.gaussian[v], 0.0, 1e-9);
  }
  EXPECT_EQ(boundary, 4 * 6);
}

TEST(Curvature, QuadCylinderHasMeanHalfOverRadiusAndZeroGaussian) {
  // Closed-around, open-ended cylinder of radius 2 made of quads.
  const int n = 64, rings = 10;
  const double r = 2.0;
  SurfaceMesh m;
  m.V.resize(n * rings, 3);
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < n; ++i)
      m.V.row(j * n + i) << r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), 0.2 * j;
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < n; ++i)
      m.add_face({j * n + i, j * n + (i + 1) % n, (j + 1) * n + (i + 1) % n, (j + 1) * n + i});
  const auto c = cagex::vertex_curvature(m);
  for (int v = n; v < n * (rings - 1); ++v) {
    ASSERT_FALSE(c.boundary[v]);
    EXPECT_NEAR(c.mean[v] * r, 0.5, 0.01);
    EXPECT_NEAR(c.gaussian[v], 0.0, 1e-9);
  }
}

TEST(Distortion, RigidMotionChangesNothing) {
  const SurfaceMesh s = icosphere(2, 1.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const SurfaceMesh d = moved(s, R, {3, -2, 5});
  EXPECT_LT(cagex::face_area_log2_ratio(s, d).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((cagex::conformal_distortion(s, d).array() - 1.0).abs().maxCoeff(), 1e-9);
  EXPECT_LT(cagex::edge_length_change(s, d).per_edge.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_TRUE(cagex::folded_faces(s, d).empty());
}

TEST(Distortion, UniformScaleDoublesEdgesAndQuadruplesAreasConformally) {
  const SurfaceMesh g = quad_grid(4);
  const SurfaceMesh d = moved(g, 2.0 * Eigen::Matrix3d::Identity(), {1, 1, 1});
  EXPECT_LT((cagex::face_area_log2_ratio(g, d).array() - 2.0).abs().maxCoeff(), 1e-9);
  EXPECT_LT((cagex::conformal_distortion(g, d).array() - 1.0).abs().maxCoeff(), 1e-9);
  const auto e = cagex::edge_length_change(g, d);
  EXPECT_EQ(e.edges.rows(), 2 * 4 * 5);
  EXPECT_LT((e.per_edge.array() - 1.0).abs().maxCoeff(), 1e-9);
  EXPECT_LT((e.per_vertex.array() - 1.0).abs().maxCoeff(), 1e-9);
}

TEST(Distortion, AnisotropicStretchGivesSingularValueRatio) {
  const SurfaceMesh g = quad_grid(3);
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 0) = 3.0;  // stretch x by 3: singular values 3 and 1 on every face
  const SurfaceMesh d = moved(g, A, Eigen::Vector3d::Zero());
  EXPECT_LT((cagex::conformal_distortion(g, d).array() - 3.0).abs().maxCoeff(), 1e-9);
  EXPECT_LT((cagex::face_area_log2_ratio(g, d).array() - std::log2(3.0)).abs().maxCoeff(), 1e-9);
  const auto e = cagex::edge_length_change(g, d);
  for (Eigen::Index k = 0; k < e.edges.rows(); ++k) {
    const bool horizontal = g.V(e.edges(k, 0), 1) == g.V(e.edges(k, 1), 1);
    EXPECT_NEAR(e.per_edge[k], horizontal ? 2.0 : 0.0, 1e-9);
  }
}

TEST(Distortion, FoldedFaceIsFlaggedAndOnlyNearby) {
  // Push the centre vertex of a flat grid far through its ring so that its
  // faces turn over: exactly the faces around it flip.
  SurfaceMesh g = quad_grid(6);
  SurfaceMesh d = g;
  const int centre = 3 * 7 + 3;
  d.V.row(centre) << 0.5 + 0.6, 0.5 + 0.6, 0.0;  // beyond the opposite corner of its ring
  const std::vector<int> inv = cagex::folded_faces(g, d);
  EXPECT_FALSE(inv.empty());
  for (int f : inv) {
    bool touches = false;
    for (int v : g.face(f)) touches |= v == centre;
    EXPECT_TRUE(touches) << "face " << f;
  }
  // Mirroring the whole mesh is a reflection, not a fold of some faces over
  // their neighbours; but flipping the orientation of all faces at once is
  // not a deformation of the same faces, so nothing else to test there.
}

TEST(Distortion, MismatchedMeshesThrow) {
  const SurfaceMesh a = quad_grid(2), b = quad_grid(3);
  try {
    cagex::face_area_log2_ratio(a, b);
    FAIL() << "no throw";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find("9 vertices"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cagex::vertex_reference_error(a.V, b.V), cagex::Error);
}

TEST(ReferenceError, TranslationIsDistanceOverDiagonal) {
  const SurfaceMesh s = icosphere(1, 1e-6);
  const Eigen::Vector3d t(3e-8, 4e-8, 0.0);  // |t| = 5e-8
  const Eigen::MatrixX3d moved_V = s.V.rowwise() + t.transpose();
  const Eigen::VectorXd e = cagex::vertex_reference_error(moved_V, s.V);
  const double expected = 5e-8 / cagex::bounding_box_diagonal(s.V);
  EXPECT_LT((e.array() - expected).abs().maxCoeff(), 1e-9 * expected);
  const cagex::QualityMap m = cagex::reference_error_map(moved_V, s.V);
  EXPECT_EQ(m.colormap, "viridis");
  EXPECT_DOUBLE_EQ(m.range.min, 0.0);
  EXPECT_NEAR(m.range.max, expected, 1e-9 * expected);
}

TEST(Ranges, SymmetricIgnoresSpikesAndPercentileIsOrdered) {
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(101, -1.0, 1.0);
  v[50] = 1e9;  // one spike
  const cagex::ScalarRange s = cagex::symmetric_range(v, 0.98);
  EXPECT_DOUBLE_EQ(s.min, -s.max);
  EXPECT_LT(s.max, 1.01);
  EXPECT_GT(s.max, 0.9);
  const cagex::ScalarRange p = cagex::percentile_range(Eigen::VectorXd::LinSpaced(11, 0.0, 10.0), 0.1, 0.9);
  EXPECT_NEAR(p.min, 1.0, 1e-12);
  EXPECT_NEAR(p.max, 9.0, 1e-12);
  const cagex::ScalarRange z = cagex::percentile_range(Eigen::VectorXd::Constant(5, 2.0));
  EXPECT_LT(z.min, z.max);
  EXPECT_DOUBLE_EQ(cagex::symmetric_range(Eigen::VectorXd::Zero(4)).max, 1.0);
}

TEST(QualityMaps, DistortionMapsHaveNamesSizesAndColourMaps) {
  const SurfaceMesh g = quad_grid(4);
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(1, 1) = 0.5;
  const auto maps = cagex::distortion_maps(g, moved(g, A, Eigen::Vector3d::Zero()));
  ASSERT_EQ(maps.size(), 4u);
  for (const auto& m : maps) {
    const int expected = m.association == cagex::Association::Face ? g.num_faces() : g.num_vertices();
    EXPECT_EQ(m.values.size(), expected) << m.name;
    EXPECT_LT(m.range.min, m.range.max) << m.name;
    EXPECT_FALSE(m.colormap.empty()) << m.name;
  }
  EXPECT_EQ(maps[0].name, "area_log2_ratio");
  EXPECT_NEAR(maps[0].values[0], -1.0, 1e-12);
  EXPECT_EQ(maps[0].colormap, "cool_warm");
  const auto c = cagex::curvature_maps(icosphere(2, 1.0));
  EXPECT_EQ(c[0].name, "mean_curvature");
  EXPECT_EQ(c[1].name, "gaussian_curvature");
}

}  // namespace
