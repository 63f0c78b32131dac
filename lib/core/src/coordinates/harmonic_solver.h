// Private to cagex_coords: the harmonic functions of one cage (Joshi et al.
// 2007) on a tetrahedral mesh of its interior, built and factorised once per
// cage and kept in a small process-wide cache, so that the coordinates of a
// second point set for the same cage (T0 after S0, the window's two filters)
// are only point location and barycentric interpolation. No CGAL here: the
// mesh is stored as plain arrays (harmonic_coordinates.cpp builds it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "cagex/coordinates/coordinates.h"

namespace cagex::coords_internal {

// Mesh_3 size criteria as multiples of the resolution h (times the cage
// diagonal): edge_size of the protected cage edges, facet_size (radius of the
// surface Delaunay balls), cell_size (tetrahedron circumradius).
struct HarmonicMeshSizes {
  double edge = 1.0;
  double facet = 1.0;
  double cell = 1.0;
  double facet_angle = 25;    // degrees, lower bound on surface triangle angles
  // Cage edges bent by more than this (degrees) are candidate features
  // (harmonic_coordinates.cpp, feature_polylines, says which are taken).
  double feature_angle = 1;
};
HarmonicMeshSizes default_harmonic_mesh_sizes();

// Refuse (Error(InvalidArgument) naming coordinates.harmonic_resolution)
// before meshing when the estimate exceeds this.
constexpr double kMaxHarmonicTetrahedra = 2e6;

// A priori number of tetrahedra of the interior mesh at this resolution:
// twice the cage volume over that of a regular tetrahedron of edge h.
double estimated_harmonic_tetrahedra(const Cage& cage, double resolution);

// The meshed and solved cage. Positions are normalised, (x - centre) / diagonal.
struct HarmonicSolution {
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  double diagonal = 1.0;
  std::vector<Eigen::Vector3d> X;                // every finite triangulation vertex
  std::vector<std::array<int, 4>> cells;         // every finite cell: vertex indices
  std::vector<std::array<int, 4>> neighbours;    // neighbour opposite vertex k, -1: infinite
  std::vector<char> in_domain;                   // cell inside the cage (in the complex)
  // Complex cells with a facet on the cage surface: (cell, opposite vertex k).
  std::vector<std::array<int, 2>> boundary_facets;
  // Harmonic coordinates at every vertex (rows of vertices outside the
  // complex are zero), row-major: one row per interpolation.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> U;
  // Walk starts: the complex cell reached for each node of a grid^3 lattice
  // over the unit cube around the cage (nodes at (i + 0.5) / grid - 0.5).
  int grid = 1;
  std::vector<int> grid_cells;
  int num_tetrahedra = 0;    // cells in the complex
  int num_mesh_vertices = 0; // vertices of those cells
  double mesh_seconds = 0;
  double solve_seconds = 0;  // assembly, factorisation and the Nc solves
  double factor_seconds = 0; // the sparse LDL^T alone (part of solve_seconds)
};

// Throws Error(InvalidArgument) naming coordinates.harmonic_resolution when
// the resolution is outside (0, 1] or the mesh estimate exceeds the limit.
void check_harmonic_resolution(const Cage& cage, double resolution);

// Meshes, assembles, factorises and solves (no cache). resolution in (0, 1].
std::shared_ptr<const HarmonicSolution> solve_harmonic(const Cage& cage, double resolution,
                                                       const HarmonicMeshSizes& sizes, int threads,
                                                       Progress* progress);

// The same through the cache of the last few cages (exact vertex coordinates,
// faces and resolution compared); hit says whether it came from the cache.
// Thread-safe: a second caller for a cage being built waits for it.
std::shared_ptr<const HarmonicSolution> cached_harmonic_solution(const Cage& cage, double resolution,
                                                                 int threads, Progress* progress,
                                                                 bool* hit);

// phi (N by Nc) of the points P at the solution: located by a walk on the
// mesh from the nearest grid node (or, should the walk stop at the boundary,
// a scan of all cells), barycentric in the cell found; points in no cell of
// the complex take the values at their closest point on the mesh boundary. Parallel over points, deterministic (independent of threads).
Eigen::MatrixXd interpolate_harmonic(const HarmonicSolution& s, const Eigen::MatrixX3d& P, int threads,
                                     Progress* progress);

}  // namespace cagex::coords_internal
