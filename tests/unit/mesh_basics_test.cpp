#include <gtest/gtest.h>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"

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
