// Private to cagex_coords: per-cage data shared by the coordinate kernels
// (unique edges, per-face edge references, unit normals, in-plane edge normals).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "fast_math.h"

namespace cagex::coords_internal {

struct Vec3 {
  double x, y, z;
};
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Precomputed, read-only during evaluation (shared by all threads).
struct CageGeometry {
  int num_vertices = 0;
  int num_faces = 0;
  std::vector<Vec3> vertices;               // Nc
  std::vector<std::array<int, 3>> faces;    // Fc, counter-clockwise seen from outside
  std::vector<std::array<int, 2>> edges;    // E unique undirected edges, a < b
  // face_edge[f][k]: edge from corner k to corner k+1 of face f, encoded as
  // 2*e (stored direction a->b) or 2*e+1 (reverse direction).
  std::vector<std::array<int, 3>> face_edge;
  std::vector<Vec3> normals;                // Fc unit outward normals
  std::vector<double> double_area;          // Fc, twice the face area
  std::vector<std::array<Vec3, 3>> edge_normals;  // Fc x 3 unit in-plane outward edge normals
  std::vector<std::array<double, 3>> edge_length; // Fc x 3
  double diagonal = 0;       // bounding-box diagonal of the cage
  double surface_tol = 0;    // points closer than this to a face are "on" it
};

// Builds the geometry of a cage that passed check_cage.
CageGeometry make_cage_geometry(const Cage& cage);

// Relative tolerance (times the cage diagonal) within which a point counts as
// lying on the cage surface, where the coordinates take their boundary values.
constexpr double kSurfaceRelTol = 1e-12;

// Per-thread scratch sized for one cage (allocated once per chunk of points).
struct Scratch {
  explicit Scratch(const CageGeometry& g)
      : a(g.num_vertices), r(g.num_vertices), c(g.edges.size()), edge_value(g.edges.size()),
        w(g.num_vertices), touching(), beta() {
    touching.reserve(16);
    beta.reserve(16);
  }
  std::vector<Vec3> a;          // v_i - x (or unit vectors u_i)
  std::vector<double> r;        // |v_i - x|
  std::vector<Vec3> c;          // per edge a_a x a_b
  std::vector<double> edge_value;  // per edge scalar (theta/2/|c| for MVC, L_e for GC)
  std::vector<double> w;        // per vertex accumulated weights
  std::vector<int> touching;    // faces the point lies on
  std::vector<std::array<double, 3>> beta;  // barycentrics of the point in those faces
};

// When x lies on face f (within geometry.surface_tol), returns true and writes
// the barycentric coordinates of its projection (clamped to the triangle).
bool on_face(const CageGeometry& g, int f, const Vec3& x, std::array<double, 3>& beta);

// Mean value coordinates of one point (Ju et al. 2005 / Floater et al. 2005):
// writes Nc weights summing to one into phi_row (stride between entries) and
// returns the winding number (1 inside, 0 outside; 1 on the surface).
double mean_value_point(const CageGeometry& g, const Vec3& x, Scratch& s, double* phi_row,
                        long stride);

// Green coordinates of one point (Lipman et al. 2008); returns the winding
// number. Valid for interior and boundary points only.
double green_point(const CageGeometry& g, const Vec3& x, Scratch& s, double* phi_row,
                   double* psi_row, long stride);

// Runs body(begin, end) over [0, n) in parallel chunks with threads threads
// (0: all), reporting progress and polling cancellation between batches.
void parallel_over_points(int n, int threads, Progress* progress, const char* stage,
                          const std::function<void(int, int)>& body);

CageCoordinates harmonic_coordinates(const Eigen::MatrixX3d& P, const Cage& cage,
                                     const CoordinateOptions& options, Progress* progress);

}  // namespace cagex::coords_internal
