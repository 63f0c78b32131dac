// validate(): topology and geometry checks on procedural meshes whose
// answers are known (Euler: V - E + F = 2C - 2g for closed surfaces).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cagex/mesh/error.h"
#include "cagex/mesh/validate.h"

namespace {

using cagex::MeshReport;
using cagex::SurfaceMesh;

SurfaceMesh cube(double scale = 1.0) {
  SurfaceMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << scale * (i & 1), scale * ((i >> 1) & 1), scale * ((i >> 2) & 1);
  // Outward-oriented quads.
  m.add_face({0, 2, 3, 1});
  m.add_face({4, 5, 7, 6});
  m.add_face({0, 1, 5, 4});
  m.add_face({2, 6, 7, 3});
  m.add_face({0, 4, 6, 2});
  m.add_face({1, 3, 7, 5});
  return m;
}

// A torus as an n x m grid of quads, wrapped both ways.
SurfaceMesh torus(int n, int m, double R = 2, double r = 0.5) {
  SurfaceMesh t;
  t.V.resize(n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.V.row(i * m + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) t.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return t;
}

// An open disk: a fan of n triangles around a centre.
SurfaceMesh disk(int n) {
  SurfaceMesh d;
  d.V.resize(n + 1, 3);
  d.V.row(0) << 0, 0, 0;
  for (int k = 0; k < n; ++k) d.V.row(k + 1) << std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n), 0;
  for (int k = 0; k < n; ++k) d.add_face({0, 1 + k, 1 + (k + 1) % n});
  return d;
}

// Two meshes side by side as one (indices of b shifted).
SurfaceMesh join(const SurfaceMesh& a, const SurfaceMesh& b, double shift) {
  SurfaceMesh m;
  m.V.resize(a.num_vertices() + b.num_vertices(), 3);
  m.V.topRows(a.num_vertices()) = a.V;
  m.V.bottomRows(b.num_vertices()) = b.V;
  m.V.bottomRows(b.num_vertices()).col(0).array() += shift;
  for (int f = 0; f < a.num_faces(); ++f) m.add_face(a.face(f).data, a.face(f).size);
  for (int f = 0; f < b.num_faces(); ++f) {
    std::vector<int> face(b.face(f).begin(), b.face(f).end());
    for (int& v : face) v += a.num_vertices();
    m.add_face(face);
  }
  return m;
}

TEST(Validate, CubeIsAClosedGenusZeroQuadMesh) {
  for (double scale : {1.0, 1e-6, 1e6}) {
    const MeshReport r = cagex::validate(cube(scale));
    EXPECT_EQ(r.num_vertices, 8);
    EXPECT_EQ(r.num_faces, 6);
    EXPECT_EQ(r.num_edges, 12);
    EXPECT_EQ(r.face_sizes.size(), 1u);
    EXPECT_EQ(r.face_sizes.at(4), 6);
    EXPECT_EQ(r.num_components, 1);
    EXPECT_EQ(r.euler_characteristic, 2);
    EXPECT_TRUE(r.closed);
    EXPECT_TRUE(r.consistently_oriented);
    ASSERT_TRUE(r.genus.has_value());
    EXPECT_EQ(*r.genus, 0);
    EXPECT_EQ(r.num_boundary_edges, 0);
    EXPECT_EQ(r.num_boundary_loops, 0);
    EXPECT_TRUE(r.is_clean());
    EXPECT_EQ(r.num_degenerate_faces, 0) << "scale " << scale;
    EXPECT_EQ(r.num_duplicate_vertices, 0);
    EXPECT_NEAR(r.bbox_diagonal, std::sqrt(3.0) * scale, 1e-15 * scale);
    EXPECT_EQ(r.bbox_max, Eigen::Vector3d::Constant(scale));
  }
}

TEST(Validate, TorusHasGenusOne) {
  const MeshReport r = cagex::validate(torus(12, 8));
  EXPECT_EQ(r.num_vertices, 96);
  EXPECT_EQ(r.num_edges, 192);
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_TRUE(r.closed);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 1);
}

TEST(Validate, GenusAddsUpOverComponents) {
  const MeshReport r = cagex::validate(join(join(cube(), torus(10, 6), 5), torus(8, 5), 10));
  EXPECT_EQ(r.num_components, 3);
  EXPECT_EQ(r.euler_characteristic, 2 + 0 + 0);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 2);
}

TEST(Validate, OpenDiskHasOneBoundaryLoop) {
  const MeshReport r = cagex::validate(disk(7));
  EXPECT_EQ(r.num_boundary_edges, 7);
  EXPECT_EQ(r.num_boundary_loops, 1);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_EQ(r.num_non_manifold_vertices, 0) << "a boundary vertex is a half-disk, manifold";
  EXPECT_TRUE(r.is_clean());
}

TEST(Validate, OpenCylinderHasTwoBoundaryLoops) {
  // A torus grid without the wrap in one direction is a tube.
  SurfaceMesh tube;
  const int n = 9, m = 4;
  tube.V.resize(n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) tube.V.row(i * m + j) << std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), j;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j + 1 < m; ++j)
      tube.add_face({i * m + j, ((i + 1) % n) * m + j, ((i + 1) % n) * m + j + 1, i * m + j + 1});
  const MeshReport r = cagex::validate(tube);
  EXPECT_EQ(r.num_boundary_loops, 2);
  EXPECT_EQ(r.num_boundary_edges, 2 * n);
}

TEST(Validate, ThreeFacesOnOneEdgeIsANonManifoldEdge) {
  SurfaceMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, -1, -1, 0;
  m.add_face({0, 1, 2});
  m.add_face({1, 0, 3});
  m.add_face({0, 1, 4});
  const MeshReport r = cagex::validate(m);
  EXPECT_EQ(r.num_non_manifold_edges, 1);
  ASSERT_EQ(r.non_manifold_edges.size(), 1u);
  EXPECT_EQ(r.non_manifold_edges[0], std::make_pair(0, 1));
  EXPECT_EQ(r.num_non_manifold_vertices, 2);  // both ends of the edge
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.is_clean());
}

TEST(Validate, TwoFansTouchingAtAVertexIsANonManifoldVertex) {
  SurfaceMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  m.add_face({0, 1, 2});
  m.add_face({0, 3, 4});
  const MeshReport r = cagex::validate(m);
  EXPECT_EQ(r.num_non_manifold_edges, 0);
  EXPECT_EQ(r.num_non_manifold_vertices, 1);
  EXPECT_EQ(r.non_manifold_vertices, std::vector<int>{0});
  EXPECT_EQ(r.num_components, 1);
  EXPECT_EQ(r.num_boundary_loops, 1) << "the two triangles' boundaries meet at the vertex";
}

TEST(Validate, DegenerateFacesZeroAreaAndRepeatedIndex) {
  for (double scale : {1.0, 1e-6, 1e6}) {
    SurfaceMesh m;
    m.V.resize(6, 3);
    m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 0.5, 1e-6, 0, 1, 1, 0;
    m.V *= scale;
    m.add_face({0, 1, 3});  // fine
    m.add_face({0, 1, 2});  // collinear: zero area
    m.add_face({0, 2, 4});  // thin (height 1e-6 of its length) but not degenerate
    m.add_face({1, 5, 5});  // repeated index
    m.add_face({0, 1, 5, 3});
    const MeshReport r = cagex::validate(m);
    EXPECT_EQ(r.num_degenerate_faces, 2) << "scale " << scale;
    EXPECT_EQ(r.degenerate_faces, (std::vector<int>{1, 3})) << "scale " << scale;
  }
}

TEST(Validate, DuplicateNonFiniteAndIsolatedVertices) {
  SurfaceMesh m = cube();
  m.V.conservativeResize(11, 3);
  m.V.row(8) = m.V.row(3);      // duplicate of vertex 3
  m.V.row(9) << NAN, 0, 0;      // non-finite
  m.V.row(10) << 0, -0.0, 0;    // duplicate of vertex 0 (-0 == +0)
  const MeshReport r = cagex::validate(m);
  EXPECT_EQ(r.num_duplicate_vertices, 2);
  EXPECT_EQ(r.duplicate_vertices, (std::vector<int>{8, 10}));
  EXPECT_EQ(r.num_non_finite_vertices, 1);
  EXPECT_EQ(r.non_finite_vertices, std::vector<int>{9});
  EXPECT_EQ(r.num_isolated_vertices, 3);
  EXPECT_EQ(r.num_components, 1);
  EXPECT_TRUE(r.bbox_max.allFinite());
  EXPECT_EQ(r.bbox_max, Eigen::Vector3d::Ones());
  ASSERT_TRUE(r.genus.has_value()) << "isolated vertices do not change the surface";
  EXPECT_EQ(*r.genus, 0);
}

TEST(Validate, AFlippedFaceIsReportedAndGenusWithheld) {
  SurfaceMesh m = cube(), flipped;
  flipped.V = m.V;
  for (int f = 0; f < m.num_faces(); ++f) {
    std::vector<int> face(m.face(f).begin(), m.face(f).end());
    if (f == 2) std::reverse(face.begin(), face.end());
    flipped.add_face(face);
  }
  const MeshReport r = cagex::validate(flipped);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_EQ(r.num_inconsistent_edges, 4);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.genus.has_value());
}

TEST(Validate, JsonAndTextForms) {
  const MeshReport closed = cagex::validate(torus(6, 4));
  const nlohmann::json j = closed;
  EXPECT_EQ(j.at("num_vertices").get<int>(), 24);
  EXPECT_EQ(j.at("genus").get<int>(), 1);
  EXPECT_EQ(j.at("face_sizes").at("4").get<int>(), 24);
  EXPECT_EQ(j.at("bbox_max").size(), 3u);
  // Round trip through text: it is real JSON.
  const nlohmann::json parsed = nlohmann::json::parse(j.dump());
  EXPECT_EQ(parsed, j);

  const nlohmann::json open = cagex::validate(disk(5));
  EXPECT_TRUE(open.at("genus").is_null());
  EXPECT_EQ(open.at("num_boundary_loops").get<int>(), 1);

  const std::string text = cagex::to_text(closed);
  EXPECT_NE(text.find("genus               1"), std::string::npos) << text;
  EXPECT_NE(text.find("24 with 4 vertices"), std::string::npos) << text;
}

TEST(CheckIsomorphic, SameConnectivityOtherPositionsPasses) {
  SurfaceMesh a = torus(6, 4), b = a;
  b.V *= 3.0;
  EXPECT_NO_THROW(cagex::check_isomorphic(a, "S0.off", b, "S1.off"));
}

TEST(CheckIsomorphic, FewerFacesNamesTheCounts) {
  SurfaceMesh a = cube(), b;
  b.V = a.V;
  for (int f = 0; f < 5; ++f) b.add_face(a.face(f).data, a.face(f).size);
  try {
    cagex::check_isomorphic(a, "S0.obj", b, "S1.obj");
    FAIL() << "no error";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find("S1.obj has 5 faces, S0.obj has 6"), std::string::npos) << e.what();
  }
}

TEST(CheckIsomorphic, FaceOfOtherSizeNamesTheFace) {
  SurfaceMesh a = cube(), b;
  b.V = a.V;
  for (int f = 0; f < 6; ++f) {
    if (f == 4) {
      b.add_face({0, 4, 6});
      b.add_face({0, 6, 2});
    } else {
      b.add_face(a.face(f).data, a.face(f).size);
    }
  }
  try {
    cagex::check_isomorphic(a, "S0.obj", b, "S1.obj");
    FAIL() << "no error";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find("face 4: S0.obj has (0 4 6 2), S1.obj has (0 4 6)"), std::string::npos)
        << e.what();
  }
}

// Every per-face check is linear in the face size (issue 19: the repeated
// index test compared all pairs, 5 to 12 s for one 100k-gon). One disc-shaped
// polygon with 200000 corners, then the same with its last corner repeating
// the first one's neighbour.
TEST(Validate, AHugePolygonValidatesInLinearTime) {
  constexpr int k = 200000;
  SurfaceMesh m;
  m.V.resize(k, 3);
  std::vector<int> face(k);
  for (int i = 0; i < k; ++i) {
    const double a = 2.0 * M_PI * i / k;
    m.V.row(i) << std::cos(a), std::sin(a), 0.0;
    face[i] = i;
  }
  m.add_face(face);
  const auto start = std::chrono::steady_clock::now();
  const MeshReport r = cagex::validate(m);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("validate: one %d-gon in %.3f s\n", k, seconds);
  // Linear: ~0.1 s in a release build, 1-2 s under AddressSanitizer on a
  // loaded machine; the quadratic check took 33 s. The bound tells them apart.
  constexpr double kLinearBound = 10.0;
  EXPECT_LT(seconds, kLinearBound);
  EXPECT_EQ(r.num_degenerate_faces, 0);
  EXPECT_EQ(r.num_boundary_edges, k);
  EXPECT_EQ(r.num_boundary_loops, 1);
  EXPECT_EQ(r.num_non_manifold_vertices, 0);

  face.back() = 1;  // vertex 1 twice, far apart in the face
  SurfaceMesh repeated;
  repeated.V = m.V;
  repeated.add_face(face);
  const auto again = std::chrono::steady_clock::now();
  const MeshReport rr = cagex::validate(repeated);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - again).count(), kLinearBound);
  EXPECT_EQ(rr.degenerate_faces, std::vector<int>{0});
}

}  // namespace
