// Quality measures against analytic answers: sphere curvature (Meyer et al.
// 2003), distortion of known linear maps, inverted faces (folds, not swung
// limbs), error to a translated reference.
#include "cagex/quality/quality.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "cagex/quality/curvature.h"
#include "cagex/quality/distortion.h"
#include "cagex/mesh/error.h"
#include "cagex/quality/folds.h"
#include "test_meshes.h"

namespace {

using cagex::SurfaceMesh;

using cagex::test::bent;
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
  // Mirrors, swung limbs and closed meshes: the InvertedFaces tests below.
}

// A closed box of quads, [0, L] x [-w/2, w/2]^2, nx by n by n quads per side,
// faces oriented outwards: an arm to swing about a joint.
SurfaceMesh box_arm(int nx, int n, double L, double w) {
  SurfaceMesh m;
  std::map<std::array<int, 3>, int> index;
  const std::array<int, 3> cells{nx, n, n};
  auto vertex = [&](std::array<int, 3> c) {
    const auto it = index.find(c);
    if (it != index.end()) return it->second;
    const int v = static_cast<int>(index.size());
    m.V.conservativeResize(v + 1, 3);
    m.V.row(v) << L * c[0] / nx, w * (double(c[1]) / n - 0.5), w * (double(c[2]) / n - 0.5);
    return index[c] = v;
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;  // e_u x e_v = e_a
    for (int side : {0, cells[a]})
      for (int i = 0; i < cells[u]; ++i)
        for (int j = 0; j < cells[v]; ++j) {
          std::array<int, 4> q;
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> c;
            c[a] = side;
            c[u] = i + (k == 1 || k == 2);
            c[v] = j + (k >= 2);
            q[k] = vertex(c);
          }
          if (side == 0)
            m.add_face({q[0], q[3], q[2], q[1]});  // outward is -e_a
          else
            m.add_face({q[0], q[1], q[2], q[3]});
        }
  }
  return m;
}

// The old measure, for contrast: faces whose normal turned by more than 90
// degrees, dot(n0, n1) < 0.
int normals_turned_past_90_degrees(const SurfaceMesh& rest, const Eigen::MatrixX3d& V1) {
  int count = 0;
  for (int f = 0; f < rest.num_faces(); ++f)
    count += cagex::face_vector_area(rest.V, rest.face(f))
                 .dot(cagex::face_vector_area(V1, rest.face(f))) < 0.0;
  return count;
}

// The far half of the arm swung rigidly by 120 degrees about a hinge on its
// top edge (the joint at x = L/2, axis z through y = w/2): every face of the
// swung half turns by 120 degrees with it, and none is folded.
TEST(InvertedFaces, LimbSwungAboutAJointIsNotInverted) {
  const SurfaceMesh arm = box_arm(16, 4, 4.0, 0.5);
  const Eigen::Vector3d pivot(2.0, 0.25, 0.0);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(2.0 * M_PI / 3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::MatrixX3d V1 = arm.V;
  for (int v = 0; v < arm.num_vertices(); ++v)
    if (arm.V(v, 0) > pivot.x() + 1e-12)
      V1.row(v) = (R * (arm.V.row(v).transpose() - pivot) + pivot).transpose();
  EXPECT_GT(normals_turned_past_90_degrees(arm, V1), 50);  // what dot(n0, n1) < 0 flagged (76)
  EXPECT_TRUE(cagex::inverted_faces(arm, V1).empty());
  SurfaceMesh swung = arm;
  swung.V = V1;
  EXPECT_TRUE(cagex::folded_faces(arm, swung).empty());
  // The same arm bent smoothly by 120 degrees, and the whole arm turned.
  const SurfaceMesh arc = bent(arm, 4.0 / (2.0 * M_PI / 3.0));
  EXPECT_TRUE(cagex::inverted_faces(arm, arc.V).empty());
  EXPECT_TRUE(cagex::inverted_faces(arm, moved(arm, R, {1, 2, 3}).V).empty());
}

// One vertex of a closed sphere moved across its ring, to twice the distance
// of one ring vertex a from the ring's centre: it crosses the far edges of
// the two faces around it that hold a, which turn over onto their neighbours
// and are the ones flagged. Pushed straight in instead (a dent: the tent
// becomes a funnel), no face turns over.
TEST(InvertedFaces, VertexPushedAcrossItsRingFoldsOnlyFacesAroundIt) {
  const SurfaceMesh s = icosphere(2, 1.0);
  const int v = 7;
  std::vector<int> around, ring;
  for (int f = 0; f < s.num_faces(); ++f)
    for (int u : s.face(f))
      if (u == v) around.push_back(f);
  for (int f : around)
    for (int u : s.face(f))
      if (u != v) ring.push_back(u);
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  for (int u : ring) centre += s.V.row(u) / static_cast<double>(ring.size());
  Eigen::MatrixX3d V1 = s.V;
  V1.row(v) = centre + 2.0 * (s.V.row(ring[0]) - centre);
  std::vector<int> holding_a;
  for (int f : around)
    if (std::find(s.face(f).begin(), s.face(f).end(), ring[0]) != s.face(f).end())
      holding_a.push_back(f);
  ASSERT_EQ(holding_a.size(), 2u);
  EXPECT_EQ(cagex::inverted_faces(s, V1), holding_a);
  V1.row(v) = centre - 2.0 * (s.V.row(v) - centre);
  EXPECT_TRUE(cagex::inverted_faces(s, V1).empty());
}

// A mirror is a reflection: on a closed mesh it turns the surface inside out
// (the signed volume changes sign), so every face counts as inverted. On an
// open flat sheet the same map of points is turning the sheet over, a
// rotation, and nothing is flagged.
TEST(InvertedFaces, MirroredClosedMeshIsInvertedEverywhere) {
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(0, 0) = -1.0;
  for (const SurfaceMesh& m : {icosphere(2, 1.0), box_arm(8, 2, 4.0, 0.5)}) {
    const std::vector<int> inv = cagex::inverted_faces(m, moved(m, mirror, {0.5, 0, 0}).V);
    EXPECT_EQ(static_cast<int>(inv.size()), m.num_faces());
  }
  const SurfaceMesh g = quad_grid(4);
  EXPECT_TRUE(cagex::inverted_faces(g, moved(g, mirror, Eigen::Vector3d::Zero()).V).empty());
  EXPECT_THROW(cagex::inverted_faces(g, g.V.topRows(3)), cagex::Error);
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

namespace {
// Issue 19: a cylinder capped by two 20000-gons took 18 s per fold check
// (every side quad visited all corners of both caps). The caps now add only
// the corners beside the shared vertex to a neighbourhood: the measure still
// flags nothing on a rigid motion and flags a side quad folded over.
TEST(InvertedFaces, HugeCapsKeepTheMeasureAndItsWorkBounded) {
  const SurfaceMesh cyl = cagex::test::capped_cylinder(20000);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_TRUE(cagex::inverted_faces(cyl, moved(cyl, R, {0.5, -1, 2}).V).empty());
  // Side quad 0 folded: its two top corners pulled down through the bottom,
  // so the quad turns upside down against its neighbourhood.
  Eigen::MatrixX3d V1 = cyl.V;
  const int n = 20000;
  V1(n + 0, 2) = -1.0;
  V1(n + 1, 2) = -1.0;
  const std::vector<int> folded = cagex::inverted_faces(cyl, V1);
  EXPECT_NE(std::find(folded.begin(), folded.end(), 0), folded.end());
  EXPECT_LT(folded.size(), 10u);
}
}  // namespace

// value_stats and histogram_counts: what the report's and the window's
// histograms print and draw.
TEST(ValueSummary, StatisticsOfTheFiniteValues) {
  Eigen::VectorXd v(7);
  v << 4, 1, 3, std::nan(""), 2, 5, std::numeric_limits<double>::infinity();
  const cagex::ValueStats s = cagex::value_stats(v);
  EXPECT_EQ(s.count, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.p95, 4.8);  // at position 0.95 x 4 = 3.8 of the sorted five: 4 + 0.8
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_EQ(cagex::value_stats(Eigen::VectorXd()).count, 0);
}

TEST(ValueSummary, HistogramCountsEndBinsTakeWhatIsBeyond) {
  Eigen::VectorXd v(6);
  v << -10, 0.1, 0.3, 0.35, 0.99, 10;
  const std::vector<double> c = cagex::histogram_counts(v, {0.0, 1.0}, 4);
  EXPECT_EQ(c, (std::vector<double>{2, 2, 0, 2}));
  const std::vector<double> flat = cagex::histogram_counts(v, {1.0, 1.0}, 3);
  EXPECT_EQ(flat[0], 6.0);
}
