// Cages (paper Sec. 3.2, Fig. 4-7): one closed, outward-oriented triangle
// cage that encloses the (aligned) source and the target. Checks: closed,
// manifold, outward, no self-intersection, every model vertex inside.
// CGAL (convex hull, quadric edge collapse, self-intersection and inside
// tests) is used inside cage_builder.cpp / cage_checks.cpp only.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <utility>
#include <string>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/enum_names.h"
#include "cagex/mesh/progress.h"

namespace cagex {

enum class CageKind {
  Box,          // axis-aligned box of all models, 8 vertices, 12 triangles
  Icosahedron,  // 12 vertices
  Sphere42,     // icosphere, one subdivision
  Sphere162,    // icosphere, two subdivisions
  File,         // a user cage file (polygon faces triangulated)
  Custom,       // convex hull of models[0], quadric edge collapse to the budget, re-hulled, enlarged
  Joint,        // the same on all models together (aligned S0 and T0, paper Fig. 7)
};
inline constexpr EnumNames<CageKind, 7> kCageKindNames{{{CageKind::Joint, "joint"},
                                                       {CageKind::Custom, "custom"},
                                                       {CageKind::Box, "box"},
                                                       {CageKind::Icosahedron, "icosahedron"},
                                                       {CageKind::Sphere42, "sphere42"},
                                                       {CageKind::Sphere162, "sphere162"},
                                                       {CageKind::File, "file"}}};
const char* to_string(CageKind kind);  // "box", "icosahedron", "sphere42", "sphere162", "file", "custom", "joint"
CageKind cage_kind_from_string(const std::string& s);  // throws Error(InvalidArgument)

struct CageOptions {
  CageKind kind = CageKind::Joint;
  int vertex_budget = 40;  // Custom / Joint: target number of cage vertices (>= 4)
  // Relative enlargement: Box scales its half extents by (1 + margin); the
  // spheres and hull cages use the smallest scale about the centre that
  // contains every point, times (1 + margin).
  double margin = 0.1;
  std::filesystem::path file;  // File: the cage mesh (any format read_mesh reads)
};

// What the cage builder found. outside[k] is the number of vertices of
// models[k] that are not strictly inside the cage.
struct CageReport {
  int num_vertices = 0;
  int num_faces = 0;
  std::vector<int> outside;
  int self_intersecting_pairs = 0;  // pairs of cage triangles that intersect
  bool flipped_orientation = false;  // File: the faces were inward and were reversed
  double scale = 1.0;                // enlargement applied about the centre
  std::vector<std::string> warnings;
};

// models: point sets the cage must enclose (N_k by 3 each). Box, spheres and
// Joint use all of them (centred on the bounding-box centre of all together);
// Custom uses models[0] only for its shape but reports on all. File reads
// options.file and only checks. Throws Error(InvalidArgument) for an empty
// model list, Error(InvalidCage) when the result is not a valid cage.
Cage build_cage(const std::vector<Eigen::MatrixX3d>& models, const CageOptions& options = {},
                CageReport* report = nullptr, Progress* progress = nullptr);

// A user cage from a mesh file: polygon faces fan-triangulated, faces reversed
// when the enclosed volume is negative, then check_cage. flipped (optional)
// says whether the faces were reversed.
Cage read_cage_file(const std::filesystem::path& path, bool* flipped = nullptr);

// Indices of the points of P (N by 3) that are not strictly inside the closed
// cage (V, F). Exact predicates (CGAL Side_of_triangle_mesh).
std::vector<int> points_outside(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                const Eigen::MatrixX3d& P);

// Number of pairs of triangles of (V, F) that intersect other than in shared
// vertices or edges (CGAL Polygon_mesh_processing::self_intersections).
int count_self_intersections(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
// The intersecting pairs themselves (face indices of F). Throws
// Error(InvalidCage) when (V, F) is not a manifold surface.
std::vector<std::pair<int, int>> self_intersecting_faces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

// Signed volume enclosed by a closed triangle mesh (positive when outward).
double signed_volume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace cagex
