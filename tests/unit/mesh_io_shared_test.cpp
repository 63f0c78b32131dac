// Reading the shared test meshes (../shared/data): counts as documented in
// its README.md; polygon faces kept through every polygon format. Skips with
// a message naming the missing path when the meshes are absent.
#include <gtest/gtest.h>

#include <map>

#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/validate.h"
#include "cagex/mesh/error.h"
#include "test_support.h"

namespace {

using cagex::SurfaceMesh;

TEST(SharedData, ElephantTriangles) {
  CAGEX_REQUIRE_SHARED(path, "elephant/elephant-gallop-01.obj");
  const SurfaceMesh m = cagex::read_mesh(path);
  EXPECT_EQ(m.num_vertices(), 42321);
  EXPECT_EQ(m.num_faces(), 84638);
  EXPECT_TRUE(m.is_triangle_mesh());
}

TEST(SharedData, QuadHorseStaysQuadsThroughEveryPolygonFormat) {
  CAGEX_REQUIRE_SHARED(path, "misc/horse_quad.obj");
  const SurfaceMesh m = cagex::read_mesh(path);
  EXPECT_EQ(m.num_vertices(), 2400);
  EXPECT_EQ(m.num_faces(), 2398);
  EXPECT_TRUE(m.is_quad_mesh());
  cagex::test::TempDir dir;
  for (const char* name : {"h.obj", "h.off", "h.ply"}) {
    cagex::write_mesh(dir / name, m);
    const SurfaceMesh back = cagex::read_mesh(dir / name);
    EXPECT_TRUE(back.same_faces(m)) << name;
    EXPECT_TRUE(back.V == m.V) << name;
  }
}

TEST(SharedData, PenguinCageMixedFaces) {
  CAGEX_REQUIRE_SHARED(path, "misc/penguin_control_mesh.obj");
  const SurfaceMesh m = cagex::read_mesh(path);
  EXPECT_EQ(m.num_vertices(), 201);
  EXPECT_EQ(m.num_faces(), 221);
  std::map<int, int> sizes;
  for (int f = 0; f < m.num_faces(); ++f) ++sizes[m.face_size(f)];
  EXPECT_EQ(sizes[3], 48);
  EXPECT_EQ(sizes[4], 169);
  EXPECT_EQ(sizes[5], 4);
}

// validate() against what ../shared/data/README.md says about each mesh.
TEST(SharedData, ValidationMatchesTheDocumentedTopology) {
  CAGEX_REQUIRE_SHARED(elephant, "elephant/elephant-gallop-01.obj");
  CAGEX_REQUIRE_SHARED(horse, "sumner/horse/horse-reference.obj");
  CAGEX_REQUIRE_SHARED(camel, "sumner/camel/camel-reference.obj");
  const cagex::MeshReport e = cagex::validate(cagex::read_mesh(elephant));
  EXPECT_TRUE(e.closed);
  ASSERT_TRUE(e.genus.has_value());
  EXPECT_EQ(*e.genus, 0);
  const cagex::MeshReport h = cagex::validate(cagex::read_mesh(horse));
  EXPECT_EQ(h.num_boundary_edges, 19);  // "a small open slit in one hoof (19 boundary edges)"
  EXPECT_FALSE(h.closed);
  const cagex::MeshReport c = cagex::validate(cagex::read_mesh(camel));
  EXPECT_EQ(c.num_boundary_edges, 5);
  EXPECT_EQ(c.num_non_manifold_edges, 26);
}

TEST(SharedData, PosesOfOneModelAreIsomorphic) {
  CAGEX_REQUIRE_SHARED(s0, "elephant/elephant-gallop-01.obj");
  CAGEX_REQUIRE_SHARED(s1, "elephant/elephant-gallop-02.obj");
  CAGEX_REQUIRE_SHARED(camel, "sumner/camel/camel-reference.obj");
  const SurfaceMesh a = cagex::read_mesh(s0), b = cagex::read_mesh(s1);
  EXPECT_NO_THROW(cagex::check_isomorphic(a, s0.string(), b, s1.string()));
  EXPECT_THROW(cagex::check_isomorphic(a, s0.string(), cagex::read_mesh(camel), camel.string()), cagex::Error);
}

}  // namespace
