// Harmonic coordinates: Joshi, Meyer, DeRose, Green, Sanocki 2007, "Harmonic
// Coordinates for Character Articulation". phi_i is the harmonic function in
// the cage interior whose boundary values are the hat function of cage vertex
// i (linear on every cage face). Discretised with linear finite elements on a
// tetrahedral mesh of the cage interior made by CGAL Mesh_3 (the cage as a
// polyhedral domain, every bent cage edge protected as a feature so that the
// cage vertices and edges are mesh vertices and edges). The interior block of
// the P1 stiffness matrix is factorised once (sparse LDL^T) and solved for all
// Nc right-hand sides; points are located in the tetrahedra and interpolated
// barycentrically. P1 elements reproduce linear functions exactly, so
// partition of unity and linear precision hold to rounding at any resolution;
// the hat functions themselves converge under refinement. All CGAL use of
// lib/core's coordinates is in this file.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/make_mesh_3.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <array>
#include <chrono>
#include <limits>
#include <unordered_map>
#include <vector>

#include "cage_geometry.h"
#include "cagex/error.h"

namespace cagex::coords_internal {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using MeshDomain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
using Tr = CGAL::Mesh_triangulation_3<MeshDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, MeshDomain::Corner_index,
                                                     MeshDomain::Curve_index>;
using MeshCriteria = CGAL::Mesh_criteria_3<Tr>;

// Barycentric coordinates of x in the tetrahedron p[0..3].
std::array<double, 4> barycentric(const std::array<Eigen::Vector3d, 4>& p, const Eigen::Vector3d& x) {
  Eigen::Matrix3d J;
  J << p[1] - p[0], p[2] - p[0], p[3] - p[0];
  const Eigen::Vector3d l = J.partialPivLu().solve(x - p[0]);
  return {1.0 - l.sum(), l[0], l[1], l[2]};
}

}  // namespace

CageCoordinates harmonic_coordinates(const Eigen::MatrixX3d& P, const Cage& cage,
                                     const CoordinateOptions& options, Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  const char* stage = "harmonic coordinates";
  if (!(options.harmonic_resolution > 0) || options.harmonic_resolution > 1) {
    throw Error(ErrorKind::InvalidArgument,
                "harmonic coordinates: resolution must be in (0, 1] (times the cage diagonal), got " +
                    std::to_string(options.harmonic_resolution));
  }
  const CageGeometry g = make_cage_geometry(cage);
  const int nc = g.num_vertices;
  // Mesh in normalised coordinates (centre at the origin, unit diagonal) so
  // that CGAL's constructions behave alike at every cage scale.
  const Eigen::RowVector3d centre =
      0.5 * (cage.V.colwise().minCoeff() + cage.V.colwise().maxCoeff());
  const double diag = g.diagonal;
  auto normalised = [&](const Eigen::RowVector3d& v) -> Eigen::Vector3d {
    return ((v - centre) / diag).transpose();
  };
  std::vector<K::Point_3> soup_points;
  for (int i = 0; i < nc; ++i) {
    // Snapped to a 2^-44 grid: the same mesh at every cage scale (the snap,
    // below 1e-13 of the diagonal, is undone by the exact boundary values).
    const Eigen::Vector3d q = (normalised(cage.V.row(i)) * 0x1p44).array().round() / 0x1p44;
    soup_points.emplace_back(q.x(), q.y(), q.z());
  }
  std::vector<std::vector<std::size_t>> soup_faces;
  for (int f = 0; f < g.num_faces; ++f) {
    soup_faces.push_back({static_cast<std::size_t>(cage.F(f, 0)), static_cast<std::size_t>(cage.F(f, 1)),
                          static_cast<std::size_t>(cage.F(f, 2))});
  }
  Polyhedron poly;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(soup_points, soup_faces, poly);
  report(progress, stage, 0.0);
  check_cancelled(progress, stage);

  MeshDomain domain(poly);
  domain.detect_features(1.0);  // every bent cage edge (> 1 degree) is a protected feature
  namespace params = CGAL::parameters;
  C3t3 c3t3;
  // Mesh_3 occasionally trips an internal assertion on a nearly flat facet;
  // a slightly different size then meshes fine.
  for (int attempt = 0;; ++attempt) {
    const double h = options.harmonic_resolution * (1.0 - 0.07 * attempt);  // diagonal is 1
    MeshCriteria criteria(params::edge_size = h, params::facet_angle = 25, params::facet_size = h,
                          params::facet_distance = h, params::cell_radius_edge_ratio = 3,
                          params::cell_size = h);
    try {
      c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
      break;
    } catch (const CGAL::Failure_exception& e) {
      if (attempt == 3) {
        throw Error(ErrorKind::NumericalFailure,
                    std::string("harmonic coordinates: CGAL Mesh_3 failed to mesh the cage: ") + e.what());
      }
    }
  }
  report(progress, stage, 0.4);
  check_cancelled(progress, stage);

  // Mesh vertices used by the interior cells; boundary vertices carry the hat
  // values, interior ones are unknowns.
  const Tr& tr = c3t3.triangulation();
  std::unordered_map<Tr::Vertex_handle, int> index;
  std::vector<Tr::Vertex_handle> vertices;
  std::vector<std::array<int, 4>> tets;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<int, 4> t;
    for (int k = 0; k < 4; ++k) {
      const Tr::Vertex_handle v = c->vertex(k);
      auto it = index.find(v);
      if (it == index.end()) {
        it = index.emplace(v, static_cast<int>(vertices.size())).first;
        vertices.push_back(v);
      }
      t[k] = it->second;
    }
    tets.push_back(t);
  }
  const int nm = static_cast<int>(vertices.size());
  if (tets.empty()) {
    throw Error(ErrorKind::NumericalFailure, "harmonic coordinates: the cage interior mesh is empty");
  }
  std::vector<Eigen::Vector3d> X(nm);
  for (int i = 0; i < nm; ++i) {
    const auto& p = tr.point(vertices[i]).point();
    X[i] = Eigen::Vector3d(p.x(), p.y(), p.z());
  }
  // Boundary values: the hat functions at the vertex's position on its cage face.
  std::vector<int> slot(nm, -1);  // interior unknown index, or -1 - boundary index
  std::vector<std::array<std::pair<int, double>, 3>> boundary_values;
  int interior = 0;
  for (int i = 0; i < nm; ++i) {
    if (c3t3.in_dimension(vertices[i]) < 3) {
      const Eigen::RowVector3d x = X[i].transpose() * diag + centre;
      const Vec3 xv{x.x(), x.y(), x.z()};
      // Closest cage face.
      int best = -1;
      double best_d = std::numeric_limits<double>::max();
      std::array<double, 3> best_beta{};
      for (int f = 0; f < g.num_faces; ++f) {
        const auto& face = g.faces[f];
        const double hgt = std::abs(dot(g.normals[f], g.vertices[face[0]] - xv));
        double outside = 0;
        for (int k = 0; k < 3; ++k) {
          outside = std::max(outside, -dot(g.edge_normals[f][k], g.vertices[face[k]] - xv));
        }
        const double d = hgt + outside;
        if (d < best_d) {
          best_d = d, best = f;
          double sum = 0;
          for (int k = 0; k < 3; ++k) {
            const double b = std::max(dot(g.edge_normals[f][k], g.vertices[face[k]] - xv), 0.0) *
                             g.edge_length[f][k];
            best_beta[(k + 2) % 3] = b;
            sum += b;
          }
          for (double& b : best_beta) b /= sum;
        }
      }
      std::array<std::pair<int, double>, 3> bv;
      for (int k = 0; k < 3; ++k) bv[k] = {g.faces[best][k], best_beta[k]};
      slot[i] = -1 - static_cast<int>(boundary_values.size());
      boundary_values.push_back(bv);
    } else {
      slot[i] = interior++;
    }
  }
  const int nb = static_cast<int>(boundary_values.size());
  Eigen::MatrixXd UB = Eigen::MatrixXd::Zero(nb, nc);
  for (int b = 0; b < nb; ++b) {
    for (const auto& [col, value] : boundary_values[b]) UB(b, col) += value;
  }
  // P1 stiffness: K_ij = sum_tets vol grad(lambda_i) . grad(lambda_j).
  std::vector<Eigen::Triplet<double>> kii, kib;
  for (const auto& t : tets) {
    Eigen::Matrix3d J;
    J << X[t[1]] - X[t[0]], X[t[2]] - X[t[0]], X[t[3]] - X[t[0]];
    const double vol = std::abs(J.determinant()) / 6.0;
    if (!(vol > 0)) continue;
    const Eigen::Matrix3d Jinv = J.inverse();
    Eigen::Matrix<double, 4, 3> G;
    G.row(1) = Jinv.row(0);
    G.row(2) = Jinv.row(1);
    G.row(3) = Jinv.row(2);
    G.row(0) = -(G.row(1) + G.row(2) + G.row(3));
    const Eigen::Matrix4d Ke = vol * G * G.transpose();
    for (int a = 0; a < 4; ++a) {
      const int ia = slot[t[a]];
      if (ia < 0) continue;
      for (int b = 0; b < 4; ++b) {
        const int ib = slot[t[b]];
        if (ib >= 0) {
          kii.emplace_back(ia, ib, Ke(a, b));
        } else {
          kib.emplace_back(ia, -1 - ib, Ke(a, b));
        }
      }
    }
  }
  Eigen::MatrixXd U(nm, nc);  // harmonic coordinates at every mesh vertex
  for (int i = 0; i < nm; ++i) {
    if (slot[i] < 0) U.row(i) = UB.row(-1 - slot[i]);
  }
  if (interior > 0) {
    Eigen::SparseMatrix<double> KII(interior, interior), KIB(interior, nb);
    KII.setFromTriplets(kii.begin(), kii.end());
    KIB.setFromTriplets(kib.begin(), kib.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(KII);
    if (ldlt.info() != Eigen::Success) {
      throw Error(ErrorKind::NumericalFailure,
                  "harmonic coordinates: factorisation of the " + std::to_string(interior) +
                      " x " + std::to_string(interior) + " interior Laplacian failed");
    }
    const Eigen::MatrixXd rhs = -(KIB * UB);
    const Eigen::MatrixXd UI = ldlt.solve(rhs);
    for (int i = 0; i < nm; ++i) {
      if (slot[i] >= 0) U.row(i) = UI.row(slot[i]);
    }
  }
  report(progress, stage, 0.8);
  check_cancelled(progress, stage);

  // Point location; points outside the meshed interior use the barycentric
  // extension of the nearest tetrahedron (by centroid).
  CageCoordinates out;
  out.kind = CoordinateKind::Harmonic;
  const int n = static_cast<int>(P.rows());
  out.phi.setZero(n, nc);
  out.psi.resize(n, 0);
  out.rest_face_normals.resize(g.num_faces, 3);
  for (int f = 0; f < g.num_faces; ++f) {
    out.rest_face_normals.row(f) << g.normals[f].x, g.normals[f].y, g.normals[f].z;
  }
  std::vector<Eigen::Vector3d> centroids;
  Tr::Cell_handle hint;
  for (int p = 0; p < n; ++p) {
    const Eigen::Vector3d x = normalised(P.row(p));
    const Tr::Cell_handle c = tr.locate(Tr::Weighted_point(Tr::Bare_point(x.x(), x.y(), x.z())), hint);
    std::array<int, 4> t{-1, -1, -1, -1};
    if (c != Tr::Cell_handle() && c3t3.is_in_complex(c)) {
      hint = c;
      for (int k = 0; k < 4; ++k) t[k] = index.at(c->vertex(k));
    } else {
      if (centroids.empty()) {
        for (const auto& tt : tets) centroids.push_back(0.25 * (X[tt[0]] + X[tt[1]] + X[tt[2]] + X[tt[3]]));
      }
      std::size_t best = 0;
      for (std::size_t k = 1; k < tets.size(); ++k) {
        if ((centroids[k] - x).squaredNorm() < (centroids[best] - x).squaredNorm()) best = k;
      }
      t = tets[best];
    }
    const std::array<double, 4> l = barycentric({X[t[0]], X[t[1]], X[t[2]], X[t[3]]}, x);
    for (int k = 0; k < 4; ++k) out.phi.row(p) += l[k] * U.row(t[k]);
  }
  const Eigen::VectorXd w = winding_numbers(P, cage, options.threads);
  for (int p = 0; p < n; ++p) {
    if (w[p] >= 0.5) continue;
    // On the surface the winding number is the interior solid angle fraction.
    const Vec3 x{P(p, 0), P(p, 1), P(p, 2)};
    bool on_surface = false;
    std::array<double, 3> beta;
    for (int f = 0; f < g.num_faces && !on_surface; ++f) on_surface = on_face(g, f, x, beta);
    if (!on_surface) out.outside.push_back(p);
  }
  out.harmonic_tetrahedra = static_cast<int>(tets.size());
  out.harmonic_mesh_vertices = nm;
  out.harmonic_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report(progress, stage, 1.0);
  return out;
}

}  // namespace cagex::coords_internal
