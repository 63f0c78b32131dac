// Cage coordinates (paper Eq. 1-3): every point p of a model is written as
//   p = sum_i phi_i(p) v_i + sum_j psi_j(p) s_j n_j
// for a closed, outward-oriented triangle cage (v_i vertices, n_j unit face
// normals, s_j per-face stretch factors). psi is zero for Mean Value and
// Harmonic coordinates.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cagex/mesh/enum_names.h"
#include "cagex/mesh/progress.h"

namespace cagex {

// A closed, consistently outward-oriented triangle cage.
struct Cage {
  Eigen::MatrixX3d V;  // Nc by 3 vertex positions
  Eigen::MatrixX3i F;  // Fc by 3 triangles, counter-clockwise seen from outside
  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
};

// Throws Error(InvalidCage) when the cage is open, non-manifold, inconsistently
// oriented, inward oriented, or has degenerate faces; the message says which
// edge or face and why. name is used in the message (e.g. the file name).
void check_cage(const Cage& cage, const std::string& name = "cage");

enum class CoordinateKind { MeanValue, Green, Harmonic };
inline constexpr EnumNames<CoordinateKind, 3> kCoordinateKindNames{
    {{CoordinateKind::MeanValue, "mvc"}, {CoordinateKind::Green, "gc"}, {CoordinateKind::Harmonic, "hc"}}};
const char* to_string(CoordinateKind kind);          // "mvc", "gc", "hc"
CoordinateKind coordinate_kind_from_string(const std::string& s);  // throws InvalidArgument

struct CageCoordinates {
  CoordinateKind kind = CoordinateKind::MeanValue;
  Eigen::MatrixXd phi;  // N by Nc, per cage vertex
  Eigen::MatrixXd psi;  // N by Fc, per cage face (Green only; 0 columns otherwise)
  // Points found outside the cage (indices into the evaluated points, ascending;
  // points on the cage surface count as inside). MVC is smooth there and still
  // valid; Green coordinates are only defined inside, so outside rows hold mean
  // value coordinates instead (psi row zero); Harmonic coordinates are undefined
  // outside (the row holds the values at the closest point of the mesh boundary).
  std::vector<int> outside;
  Eigen::MatrixX3d rest_face_normals;  // Fc by 3, unit outward normals of the rest cage
  // Harmonic coordinates only: size of the tetrahedral mesh of the cage
  // interior and the seconds spent meshing and solving.
  int harmonic_tetrahedra = 0;
  int harmonic_mesh_vertices = 0;
  double harmonic_seconds = 0;  // this call, all of it
  // The mesh and its harmonic functions are built once per cage and
  // resolution and kept for the next calls (see clear_harmonic_cache):
  // cache_hit says this call reused them; the mesh and solve seconds are
  // those of the build (in this call or an earlier one).
  bool harmonic_cache_hit = false;
  double harmonic_mesh_seconds = 0;   // CGAL Mesh_3
  double harmonic_solve_seconds = 0;  // assembly, factorisation, Nc solves
};

struct CoordinateOptions {
  int threads = 0;  // 0: all hardware threads
  // Harmonic coordinates: target tetrahedron edge length relative to the cage
  // bounding-box diagonal.
  double harmonic_resolution = 0.03;
};

// Coordinates of P (N by 3) with respect to cage (checked with check_cage).
// Throws Error(InvalidCage) for a bad cage, NonFinite for a non-finite point,
// Cancelled when progress asks, NumericalFailure when harmonic meshing fails,
// InvalidArgument when the harmonic mesh would be too large (more than about
// two million tetrahedra: coordinates.harmonic_resolution too small).
CageCoordinates compute_coordinates(CoordinateKind kind, const Eigen::MatrixX3d& P,
                                    const Cage& cage, const CoordinateOptions& options = {},
                                    Progress* progress = nullptr);

// Forgets the harmonic meshes kept between compute_coordinates calls (the
// last two cages); the next call for any cage meshes it afresh. Thread-safe.
void clear_harmonic_cache();

// New positions of the points for the moved cage vertices deformed_V (Nc by 3,
// same faces as the rest cage): phi * deformed_V, plus for Green coordinates
// psi * (s_j n_j) with n_j the deformed unit normals and s_j the per-face
// stretch factors (Lipman et al. 2008, Sec. 4.1).
Eigen::MatrixX3d deform(const CageCoordinates& coords, const Cage& rest_cage,
                        const Eigen::MatrixX3d& deformed_V);

// The Green face term only: rows are s_j n_j of the deformed cage (Fc by 3).
Eigen::MatrixX3d green_scaled_normals(const Cage& rest_cage, const Eigen::MatrixX3d& deformed_V);

// One face of it: u, v the rest face's edge vectors (corner 0 to 1 and 0 to
// 2), ud, vd the deformed ones. Returns false (and sn = 0) when the deformed
// face has zero area.
bool green_scaled_normal(const Eigen::Vector3d& u, const Eigen::Vector3d& v, const Eigen::Vector3d& ud,
                         const Eigen::Vector3d& vd, Eigen::Vector3d& sn);

// Generalised winding numbers (sum of signed face solid angles / 4 pi) of the
// points P (N by 3) with respect to the checked cage: 1 inside, 0 outside.
Eigen::VectorXd winding_numbers(const Eigen::MatrixX3d& P, const Cage& cage, int threads = 0);

}  // namespace cagex
