// Mesh validation: a report of what a mesh is (counts, face sizes,
// components, boundary, genus) and what is wrong with it (non-manifold
// elements, degenerate faces, duplicate vertices, non-finite coordinates),
// and the pair check of the sources S0 / S1.
#pragma once

#include <Eigen/Core>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cagex/mesh/mesh.h"

namespace cagex {

struct MeshReport {
  // How many indices of each problem are listed (the counts are complete).
  static constexpr int kMaxListed = 10;

  int num_vertices = 0;
  int num_faces = 0;
  int num_edges = 0;                       // distinct undirected edges
  std::map<int, int> face_sizes;           // face size -> number of faces
  int num_components = 0;                  // connected by shared vertices (isolated vertices not counted)
  int num_isolated_vertices = 0;           // vertices no face refers to
  int num_boundary_edges = 0;              // edges with exactly one face
  int num_boundary_loops = 0;              // connected chains of boundary edges
  int euler_characteristic = 0;            // V - E + F over the referenced vertices
  bool closed = false;                     // no boundary edge, no non-manifold edge or vertex
  bool consistently_oriented = true;       // every interior edge is used once in each direction
  int num_inconsistent_edges = 0;          // interior edges used twice in the same direction
  // Total genus of the closed components, from Euler: chi = 2C - 2g; only
  // when closed, manifold and consistently oriented (else nullopt).
  std::optional<int> genus;

  int num_non_manifold_edges = 0;          // edges with 3 or more faces
  std::vector<std::pair<int, int>> non_manifold_edges;  // first few, as vertex pairs (a < b)
  // Vertices whose faces do not form one fan (a disk or a half-disk): the
  // link of the vertex is not a single path or cycle. Includes the endpoints
  // of non-manifold edges and "bow-tie" vertices where two fans touch.
  int num_non_manifold_vertices = 0;
  std::vector<int> non_manifold_vertices;
  // Faces with a repeated vertex index, or zero area: |vector area| <=
  // 1e-12 * (longest edge)^2, a tolerance relative to the face's own size.
  int num_degenerate_faces = 0;
  std::vector<int> degenerate_faces;
  // Vertices at exactly the position of a vertex with a smaller index.
  int num_duplicate_vertices = 0;
  std::vector<int> duplicate_vertices;
  int num_non_finite_vertices = 0;         // vertices with a NaN or inf coordinate
  std::vector<int> non_finite_vertices;

  // Bounding box of the finite vertices (zeros when there are none).
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  double bbox_diagonal = 0.0;

  bool is_triangle_mesh() const { return face_sizes.size() == 1 && face_sizes.count(3) == 1; }
  // No non-manifold element, degenerate face or non-finite coordinate.
  bool is_clean() const {
    return num_non_manifold_edges == 0 && num_non_manifold_vertices == 0 && num_degenerate_faces == 0 &&
           num_non_finite_vertices == 0;
  }
};

// Everything in MeshReport, for any mesh (faces must refer to existing
// vertices; read_mesh guarantees it). O((V + corners) log) time.
MeshReport validate(const SurfaceMesh& mesh);

// nlohmann::json j = report; (keys as the field names, lists as arrays)
void to_json(nlohmann::json& j, const MeshReport& report);
// A few lines for people, e.g. in `cagex info`.
std::string to_text(const MeshReport& report);

// S0 and S1 must be the same mesh in two poses: the same vertex count and the
// same face list. Throws Error(Mismatch) saying where they first differ:
//   "S1.obj has 8430 vertices, S0.obj has 8431"
//   "face 17: S0.obj has (3 8 9), S1.obj has (3 9 8)"
void check_isomorphic(const SurfaceMesh& s0, const std::string& name0, const SurfaceMesh& s1,
                      const std::string& name1);

}  // namespace cagex
