// The one surface-mesh type of lib/core: double positions and polygon faces of
// any size (triangles, quads, mixed), several components, open boundaries
// allowed. Faces are kept exactly as read: a quad mesh stays a quad mesh.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

namespace cagex {

// A view on one face's vertex indices.
struct FaceRef {
  const int* data;
  int size;
  const int* begin() const { return data; }
  const int* end() const { return data + size; }
  int operator[](int i) const { return data[i]; }
};

class SurfaceMesh {
 public:
  // V  #V by 3 vertex positions.
  Eigen::MatrixX3d V;

  SurfaceMesh() : face_start_{0} {}

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(face_start_.size()) - 1; }
  int face_size(int f) const { return face_start_[f + 1] - face_start_[f]; }
  FaceRef face(int f) const { return {face_vertices_.data() + face_start_[f], face_size(f)}; }

  // Appends a face (indices into V). No validation here: see validate.h.
  void add_face(const int* indices, int count);
  void add_face(std::initializer_list<int> indices) {
    add_face(indices.begin(), static_cast<int>(indices.size()));
  }
  void add_face(const std::vector<int>& indices) {
    add_face(indices.data(), static_cast<int>(indices.size()));
  }
  void reserve_faces(std::size_t faces, std::size_t corners);
  void clear_faces();

  // Concatenated face vertex indices and the CSR offsets (size #F + 1).
  const std::vector<int>& face_vertices() const { return face_vertices_; }
  const std::vector<int>& face_starts() const { return face_start_; }
  int num_corners() const { return static_cast<int>(face_vertices_.size()); }

  bool is_triangle_mesh() const;
  bool is_quad_mesh() const;
  int max_face_size() const;

  // F  #F by 3 triangle indices; throws Error(InvalidArgument) if any face is
  // not a triangle (use triangulate() for polygon meshes).
  Eigen::MatrixX3i triangles() const;

  // Same connectivity (face list) as other, vertex positions aside.
  bool same_faces(const SurfaceMesh& other) const { return face_start_ == other.face_start_ && face_vertices_ == other.face_vertices_; }

  static SurfaceMesh from_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

 private:
  std::vector<int> face_vertices_;
  std::vector<int> face_start_;
};

// The undirected edges of the polygon faces (each once, a < b, sorted; a
// repeated index gives no edge), #E by 2. with_polygon_diagonals: also one
// diagonal (corner 0 - corner 2) of each quad, and the fan diagonals of larger
// polygons, so that the edge graph is rigid.
Eigen::MatrixX2i mesh_edges(const SurfaceMesh& mesh, bool with_polygon_diagonals = false);

// Fan triangulation of every polygon face (a triangle stays itself).
// face_of_triangle (optional) receives, for each output triangle, the polygon
// face it came from. Used by algorithms that need triangles internally; the
// mesh handed back to the user keeps its polygons.
Eigen::MatrixX3i triangulate(const SurfaceMesh& mesh, std::vector<int>* face_of_triangle = nullptr);

// Axis-aligned bounding box diagonal length (0 for an empty mesh).
double bounding_box_diagonal(const Eigen::MatrixX3d& V);

}  // namespace cagex
