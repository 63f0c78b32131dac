// Harmonic coordinates: Joshi, Meyer, DeRose, Green, Sanocki 2007, "Harmonic
// Coordinates for Character Articulation". phi_i is the harmonic function in
// the cage interior whose boundary values are the hat function of cage vertex
// i (linear on every cage face). Discretised with linear finite elements on a
// tetrahedral mesh of the cage interior made by CGAL Mesh_3 (the cage as a
// polyhedral domain, cage edges protected as features so that the cage
// vertices and the bent edges are mesh vertices and edges; see
// feature_polylines). The interior block of
// the P1 stiffness matrix is factorised once (sparse LDL^T) and solved for all
// Nc right-hand sides; points are located in the tetrahedra and interpolated
// barycentrically. P1 elements reproduce linear functions exactly, so
// partition of unity and linear precision hold to rounding at any resolution;
// the hat functions themselves converge under refinement. All CGAL use of
// lib/core's coordinates is in this file.
//
// Meshing and solving cost seconds and depend on the cage only, so the solved
// mesh is kept (harmonic_solver.h) and every further point set for the same
// cage costs a walk and an interpolation per point (issue 12).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/make_mesh_3.h>
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>
#include <vector>

#include "cage_geometry.h"
#include "cagex/mesh/error.h"
#include "harmonic_solver.h"

namespace cagex::coords_internal {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using MeshDomain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
using Tr = CGAL::Mesh_triangulation_3<MeshDomain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, MeshDomain::Corner_index,
                                                     MeshDomain::Curve_index>;
using MeshCriteria = CGAL::Mesh_criteria_3<Tr>;
using Clock = std::chrono::steady_clock;

const char* const kStage = "harmonic coordinates";
const char* const kInterpolationStage = "harmonic coordinates: interpolation";

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string number(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

// Barycentric coordinates of x in the cell c: the signed volumes of the cell
// with vertex k replaced by x over their sum (finite for any cell of positive
// volume, however flat).
std::array<double, 4> cell_barycentric(const HarmonicSolution& s, int c, const Eigen::Vector3d& x) {
  const auto& t = s.cells[c];
  std::array<double, 4> l;
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    std::array<Eigen::Vector3d, 4> q = {s.X[t[0]], s.X[t[1]], s.X[t[2]], s.X[t[3]]};
    q[k] = x;
    l[k] = (q[1] - q[0]).dot((q[2] - q[0]).cross(q[3] - q[0]));
    sum += l[k];
  }
  for (double& v : l) v /= sum;
  return l;
}

// Signed distance of x from the plane of facet k of cell c, positive on the
// side of vertex k.
double facet_side(const HarmonicSolution& s, int c, int k, const Eigen::Vector3d& x) {
  const auto& t = s.cells[c];
  const Eigen::Vector3d& a = s.X[t[(k + 1) % 4]];
  const Eigen::Vector3d n = (s.X[t[(k + 2) % 4]] - a).cross(s.X[t[(k + 3) % 4]] - a);
  const double side = n.dot(s.X[t[k]] - a) > 0 ? 1.0 : -1.0;
  const double len = n.norm();
  return len > 0 ? side * n.dot(x - a) / len : 0.0;
}

// Visibility walk (Devillers, Pion, Teillaud 2002) inside the complex from
// cell start towards x, leaving each cell through the facet that x lies
// farthest beyond (signed distances) among those with a complex cell behind
// them; deterministic for a given start. Cells outside the complex are never
// entered: flat ones lie on the cage faces (coplanar surface vertices), and
// their facet sides are rounding noise. Returns the cell containing x (to
// 1e-12 of the diagonal) or -1 when the walk is stopped by the boundary or
// takes too long; last is the cell where it stopped.
int walk(const HarmonicSolution& s, const Eigen::Vector3d& x, int start, int& last) {
  constexpr double kTol = 1e-12;
  constexpr int kMaxSteps = 20000;
  int c = start;
  for (int step = 0; step < kMaxSteps; ++step) {
    last = c;
    int k = -1;
    double worst = -kTol;
    bool inside = true;
    for (int j = 0; j < 4; ++j) {
      const double d = facet_side(s, c, j, x);
      if (!(d < -kTol)) continue;
      inside = false;
      const int n = s.neighbours[c][j];
      if (n >= 0 && s.in_domain[n] && d < worst) worst = d, k = j;
    }
    if (inside) return c;
    if (k < 0) return -1;
    c = s.neighbours[c][k];
  }
  return -1;
}

// The complex cell containing x found by trying every one (the cell with the
// largest smallest barycentric coordinate, when that is above -1e-9), or -1.
// For the few points a walk cannot reach (past a concave part of the cage).
int scan_cells(const HarmonicSolution& s, const Eigen::Vector3d& x) {
  int best = -1;
  double best_min = -1e-9;
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    if (!s.in_domain[c]) continue;
    const std::array<double, 4> l = cell_barycentric(s, static_cast<int>(c), x);
    const double m = *std::min_element(l.begin(), l.end());
    if (m > best_min) best_min = m, best = static_cast<int>(c);
  }
  return best;
}

// Closest point to x on the triangle a b c (Ericson, Real-Time Collision
// Detection, 5.1.5, by Voronoi regions).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = x - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = x - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = x - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// For a point outside the meshed interior: the closest point on the mesh
// boundary (first facet on ties) and the complex cell under that facet. The
// mesh boundary is the cage surface where cage edges are protected; near the
// others it cuts the corner by at most the facet distance, and points there
// take the values at their closest boundary point (bounded, where the
// barycentric extension of a thin boundary tetrahedron is not).
int nearest_boundary_point(const HarmonicSolution& s, const Eigen::Vector3d& x, Eigen::Vector3d& y) {
  double best = std::numeric_limits<double>::infinity();
  int best_cell = 0;
  y = x;
  for (const auto& [c, k] : s.boundary_facets) {
    const auto& t = s.cells[c];
    const Eigen::Vector3d q = closest_on_triangle(x, s.X[t[(k + 1) % 4]], s.X[t[(k + 2) % 4]], s.X[t[(k + 3) % 4]]);
    const double d = (q - x).squaredNorm();
    if (d < best) best = d, best_cell = c, y = q;
  }
  return best_cell;
}

// make_mesh_3, with cancellation: Mesh_3 polls an atomic flag, which the
// calling thread (the only one that talks to progress) sets when asked.
// max_vertices bounds the mesh should the a priori estimate be far off.
C3t3 make_mesh(const MeshDomain& domain, const MeshCriteria& criteria, double resolution,
               std::size_t max_vertices, Progress* progress) {
  namespace params = CGAL::parameters;
  std::atomic<bool> stop{false};
  CGAL::Mesh_error_code code = CGAL::CGAL_MESH_3_NO_ERROR;
  auto run = [&] {
    const auto options = params::mesh_3_options(params::pointer_to_stop_atomic_boolean = &stop,
                                                params::maximal_number_of_vertices = max_vertices,
                                                params::pointer_to_error_code = &code);
    // No sliver exudation: tried (issue 12), it moved the boundary of the
    // complex off the faces of an icosahedron cage (linear precision lost by
    // 0.16 of the diagonal); the walk and the interpolation cope with slivers.
    return CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude(), options);
  };
  C3t3 c3t3;
  if (!progress) {
    c3t3 = run();
  } else {
    std::atomic<bool> done{false};
    std::exception_ptr error;
    std::thread worker([&] {
      try {
        c3t3 = run();
      } catch (...) {
        error = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!stop && progress->cancelled()) stop = true;
    }
    worker.join();
    if (error) std::rethrow_exception(error);
    if (stop) {
      check_cancelled(progress, kStage);
      throw Error(ErrorKind::Cancelled, std::string(kStage) + ": cancelled");
    }
  }
  if (code == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED) {
    throw Error(ErrorKind::InvalidArgument,
                "coordinates.harmonic_resolution " + number(resolution) + ": the mesh of the cage interior passed " +
                    std::to_string(max_vertices) + " vertices; use a coarser resolution");
  }
  return c3t3;
}

// The cage edges protected as features (one polyline each), so that every
// cage vertex is a mesh vertex (a polyline end) and the bent edges are mesh
// edges. Not all of them: Mesh_3 refines the protection of two features
// meeting at a small angle down to the gap between them, whatever the
// resolution, and cages made from convex hulls have triangles with 1-3
// degree corners (issue 12: 420,000 tetrahedra at every resolution for the
// default joint cage of the examples). So edges are taken greedily, most bent
// first, skipping one that would make less than kMinFeatureAngle with an
// edge already taken at either end; then every vertex still without one gets
// its incident edge that is farthest (in angle) from those taken. Edges left
// out are only approximated by the surface mesh (within the facet distance);
// boundary vertices still lie on the cage faces, so partition of unity and
// linear precision stay exact.
std::vector<std::vector<K::Point_3>> feature_polylines(const Cage& cage, const std::vector<K::Point_3>& points,
                                                       double feature_angle) {
  constexpr double kMinFeatureAngle = 15;  // degrees
  const int nv = cage.num_vertices();
  auto dir = [&](int a, int b) {
    return Eigen::Vector3d(points[b].x() - points[a].x(), points[b].y() - points[a].y(),
                           points[b].z() - points[a].z()).normalized();
  };
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (int f = 0; f < cage.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = cage.F(f, k), b = cage.F(f, (k + 1) % 3);
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  }
  auto normal = [&](int f) {
    return dir(cage.F(f, 0), cage.F(f, 1)).cross(dir(cage.F(f, 0), cage.F(f, 2))).normalized();
  };
  struct Edge {
    int a, b;
    double bend;  // degrees between the two face normals
  };
  std::vector<Edge> edges;
  for (const auto& [ab, faces] : edge_faces) {
    const double c = std::clamp(normal(faces[0]).dot(normal(faces[1])), -1.0, 1.0);
    edges.push_back({ab.first, ab.second, std::acos(c) * 180 / M_PI});
  }
  std::stable_sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.bend > y.bend; });
  std::vector<std::vector<int>> taken_at(nv);  // other ends of the taken edges at each vertex
  // Smallest angle (degrees) of edge a-b to the edges taken at a and at b.
  auto clearance = [&](int a, int b) {
    double m = 180;
    for (const auto& [v, w] : {std::pair<int, int>{a, b}, std::pair<int, int>{b, a}}) {
      for (int u : taken_at[v]) {
        m = std::min(m, std::acos(std::clamp(dir(v, w).dot(dir(v, u)), -1.0, 1.0)) * 180 / M_PI);
      }
    }
    return m;
  };
  std::vector<std::vector<K::Point_3>> polylines;
  auto take = [&](int a, int b) {
    taken_at[a].push_back(b);
    taken_at[b].push_back(a);
    polylines.push_back({points[a], points[b]});
  };
  for (const Edge& e : edges) {
    if (e.bend > feature_angle && clearance(e.a, e.b) >= kMinFeatureAngle) take(e.a, e.b);
  }
  for (int v = 0; v < nv; ++v) {
    if (!taken_at[v].empty()) continue;
    int best = -1;
    double best_clearance = -1;
    for (std::size_t i = 0; i < edges.size(); ++i) {
      if (edges[i].a != v && edges[i].b != v) continue;
      const double c = clearance(edges[i].a, edges[i].b);
      if (c > best_clearance) best_clearance = c, best = static_cast<int>(i);
    }
    if (best >= 0) take(edges[best].a, edges[best].b);
  }
  return polylines;
}

// The cage as a Mesh_3 domain in normalised coordinates, meshed.
C3t3 mesh_cage_interior(const Cage& cage, const HarmonicSolution& s, double resolution,
                        const HarmonicMeshSizes& sizes, Progress* progress) {
  std::vector<K::Point_3> soup_points;
  for (int i = 0; i < cage.num_vertices(); ++i) {
    // Snapped to a 2^-44 grid: the same mesh at every cage scale (the snap,
    // below 1e-13 of the diagonal, is undone by the exact boundary values).
    const Eigen::Vector3d q =
        (((cage.V.row(i) - s.centre) / s.diagonal).transpose() * 0x1p44).array().round() / 0x1p44;
    soup_points.emplace_back(q.x(), q.y(), q.z());
  }
  std::vector<std::vector<std::size_t>> soup_faces;
  for (int f = 0; f < cage.num_faces(); ++f) {
    soup_faces.push_back({static_cast<std::size_t>(cage.F(f, 0)), static_cast<std::size_t>(cage.F(f, 1)),
                          static_cast<std::size_t>(cage.F(f, 2))});
  }
  Polyhedron poly;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(soup_points, soup_faces, poly);
  MeshDomain domain(poly);
  const std::vector<std::vector<K::Point_3>> features = feature_polylines(cage, soup_points, sizes.feature_angle);
  domain.add_features(features.begin(), features.end());
  namespace params = CGAL::parameters;
  const auto max_vertices = static_cast<std::size_t>(kMaxHarmonicTetrahedra / 2);
  // Mesh_3 occasionally trips an internal assertion on a nearly flat facet;
  // a slightly different size then meshes fine.
  for (int attempt = 0;; ++attempt) {
    const double h = resolution * (1.0 - 0.07 * attempt);  // diagonal is 1
    MeshCriteria criteria(params::edge_size = sizes.edge * h, params::facet_angle = sizes.facet_angle,
                          params::facet_size = sizes.facet * h, params::facet_distance = sizes.facet * h,
                          params::cell_radius_edge_ratio = 3, params::cell_size = sizes.cell * h);
    try {
      return make_mesh(domain, criteria, resolution, max_vertices, progress);
    } catch (const CGAL::Failure_exception& e) {
      if (attempt == 3) {
        throw Error(ErrorKind::NumericalFailure,
                    std::string("harmonic coordinates: CGAL Mesh_3 failed to mesh the cage: ") + e.what());
      }
    }
  }
}

// Copies the triangulation into s (vertices, finite cells, neighbours, the
// complex and its boundary facets); returns the dimension of each vertex in
// the complex (3 interior, < 3 on the cage surface).
std::vector<int> copy_triangulation(const C3t3& c3t3, HarmonicSolution& s) {
  const Tr& tr = c3t3.triangulation();
  std::unordered_map<Tr::Vertex_handle, int> vertex_index;
  std::vector<int> dimension;
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
    vertex_index.emplace(v, static_cast<int>(s.X.size()));
    const auto& p = tr.point(v).point();
    s.X.emplace_back(p.x(), p.y(), p.z());
    dimension.push_back(c3t3.in_dimension(v));
  }
  std::unordered_map<Tr::Cell_handle, int> cell_index;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    cell_index.emplace(c, static_cast<int>(s.cells.size()));
    std::array<int, 4> t;
    for (int k = 0; k < 4; ++k) t[k] = vertex_index.at(c->vertex(k));
    s.cells.push_back(t);
    s.in_domain.push_back(c3t3.is_in_complex(c) ? 1 : 0);
  }
  s.neighbours.resize(s.cells.size());
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    const int i = cell_index.at(c);
    for (int k = 0; k < 4; ++k) {
      const Tr::Cell_handle n = c->neighbor(k);
      s.neighbours[i][k] = tr.is_infinite(n) ? -1 : cell_index.at(n);
      if (s.in_domain[i] && (s.neighbours[i][k] < 0 || !s.in_domain[s.neighbours[i][k]])) {
        s.boundary_facets.push_back({i, k});
      }
    }
  }
  return dimension;
}

// Hat-function values at a point x of the cage surface: the barycentric
// coordinates on the nearest cage face, as (cage vertex, value) pairs.
std::array<std::pair<int, double>, 3> hat_values(const CageGeometry& g, const Vec3& xv) {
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
  return bv;
}

// Runs body(begin, end) over column blocks of [0, n) on threads threads.
void parallel_columns(int n, int threads, const std::function<void(int, int)>& body) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
  });
}

// P1 Laplace problem on the complex (Joshi et al. 2007, Sec. 3): boundary
// vertices carry the hat values, interior ones are solved for, all Nc columns
// against one factorisation. Fills s.U.
void solve_on_mesh(const Cage& cage, const std::vector<int>& dimension, int threads, Progress* progress,
                   HarmonicSolution& s) {
  const CageGeometry g = make_cage_geometry(cage);
  const int nc = g.num_vertices;
  const int nv = static_cast<int>(s.X.size());
  std::vector<char> used(nv, 0);
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    if (!s.in_domain[c]) continue;
    ++s.num_tetrahedra;
    for (int v : s.cells[c]) used[v] = 1;
  }
  // slot: interior unknown index, or -1 - boundary index; unused vertices none.
  std::vector<int> slot(nv, std::numeric_limits<int>::min());
  std::vector<std::array<std::pair<int, double>, 3>> boundary_values;
  int interior = 0;
  for (int i = 0; i < nv; ++i) {
    if (!used[i]) continue;
    ++s.num_mesh_vertices;
    if (dimension[i] < 3) {
      if (boundary_values.size() % 4096 == 0) check_cancelled(progress, kStage);
      const Eigen::RowVector3d x = s.X[i].transpose() * s.diagonal + s.centre;
      slot[i] = -1 - static_cast<int>(boundary_values.size());
      boundary_values.push_back(hat_values(g, Vec3{x.x(), x.y(), x.z()}));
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
  kii.reserve(16 * static_cast<std::size_t>(s.num_tetrahedra));
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    if (c % 65536 == 0) check_cancelled(progress, kStage);
    if (!s.in_domain[c]) continue;
    const auto& t = s.cells[c];
    Eigen::Matrix3d J;
    J << s.X[t[1]] - s.X[t[0]], s.X[t[2]] - s.X[t[0]], s.X[t[3]] - s.X[t[0]];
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
  s.U.setZero(nv, nc);
  for (int i = 0; i < nv; ++i) {
    if (used[i] && slot[i] < 0) s.U.row(i) = UB.row(-1 - slot[i]);
  }
  if (interior == 0) return;
  Eigen::SparseMatrix<double> KII(interior, interior), KIB(interior, nb);
  KII.setFromTriplets(kii.begin(), kii.end());
  KIB.setFromTriplets(kib.begin(), kib.end());
  kii = {}, kib = {};
  check_cancelled(progress, kStage);
  const auto factor_start = Clock::now();
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(KII);
  s.factor_seconds = seconds_since(factor_start);
  if (ldlt.info() != Eigen::Success) {
    throw Error(ErrorKind::NumericalFailure, "harmonic coordinates: factorisation of the " +
                                                 std::to_string(interior) + " x " + std::to_string(interior) +
                                                 " interior Laplacian failed");
  }
  check_cancelled(progress, kStage);
  const Eigen::MatrixXd rhs = -(KIB * UB);
  // Columns are independent (one triangular solve each), so solving them in
  // blocks on several threads gives the same bits as one solve.
  Eigen::MatrixXd UI(interior, nc);
  parallel_columns(nc, threads, [&](int begin, int end) {
    UI.middleCols(begin, end - begin) = ldlt.solve(rhs.middleCols(begin, end - begin));
  });
  for (int i = 0; i < nv; ++i) {
    if (used[i] && slot[i] >= 0) s.U.row(i) = UI.row(slot[i]);
  }
}

// Lattice of walk starts (complex cells) over the cage's box, filled by one
// walk per node from the previous node's cell (short walks, deterministic).
void build_walk_grid(HarmonicSolution& s, Progress* progress) {
  s.grid = std::clamp(static_cast<int>(std::cbrt(s.cells.size() / 8.0)), 1, 48);
  const int G = s.grid;
  s.grid_cells.assign(static_cast<std::size_t>(G) * G * G, 0);
  int last = static_cast<int>(std::find(s.in_domain.begin(), s.in_domain.end(), 1) - s.in_domain.begin());
  for (int i = 0; i < G; ++i) {
    check_cancelled(progress, kStage);
    for (int j = 0; j < G; ++j) {
      for (int k = 0; k < G; ++k) {
        const Eigen::Vector3d x = (Eigen::Vector3d(i, j, k).array() + 0.5) / G - 0.5;
        walk(s, x, last, last);
        s.grid_cells[(static_cast<std::size_t>(i) * G + j) * G + k] = last;
      }
    }
  }
}

int grid_start(const HarmonicSolution& s, const Eigen::Vector3d& x) {
  std::array<int, 3> ijk;
  for (int a = 0; a < 3; ++a) {
    ijk[a] = std::clamp(static_cast<int>(std::floor((x[a] + 0.5) * s.grid)), 0, s.grid - 1);
  }
  return s.grid_cells[(static_cast<std::size_t>(ijk[0]) * s.grid + ijk[1]) * s.grid + ijk[2]];
}

}  // namespace

HarmonicMeshSizes default_harmonic_mesh_sizes() { return HarmonicMeshSizes{}; }

double estimated_harmonic_tetrahedra(const Cage& cage, double resolution) {
  const double diag = (cage.V.colwise().maxCoeff() - cage.V.colwise().minCoeff()).norm();
  double volume = 0;  // divergence theorem, about vertex 0 (closed, outward cage)
  for (int f = 0; f < cage.num_faces(); ++f) {
    const Eigen::Vector3d a = (cage.V.row(cage.F(f, 0)) - cage.V.row(0)).transpose() / diag;
    const Eigen::Vector3d b = (cage.V.row(cage.F(f, 1)) - cage.V.row(0)).transpose() / diag;
    const Eigen::Vector3d c = (cage.V.row(cage.F(f, 2)) - cage.V.row(0)).transpose() / diag;
    volume += a.dot(b.cross(c)) / 6.0;
  }
  // A regular tetrahedron with edge h has volume h^3 / (6 sqrt 2); Mesh_3
  // grades finer near the protected edges: 1.9 times that count for the
  // joint cage of the examples (20,747 against 10,966), hence the 2.
  const double h = resolution;
  return 2.0 * std::abs(volume) / (h * h * h / (6.0 * std::sqrt(2.0)));
}

void check_harmonic_resolution(const Cage& cage, double resolution) {
  if (!(resolution > 0) || resolution > 1) {
    throw Error(ErrorKind::InvalidArgument,
                "coordinates.harmonic_resolution: must be in (0, 1] (times the cage diagonal), got " +
                    number(resolution));
  }
  const double estimate = estimated_harmonic_tetrahedra(cage, resolution);
  if (!(estimate <= kMaxHarmonicTetrahedra)) {
    // The estimate scales as resolution^-3.
    const double coarsest_refused = resolution * std::cbrt(estimate / kMaxHarmonicTetrahedra);
    throw Error(ErrorKind::InvalidArgument,
                "coordinates.harmonic_resolution " + number(resolution) +
                    ": the cage interior would take about " + number(estimate) +
                    " tetrahedra, more than the limit of " + number(kMaxHarmonicTetrahedra) +
                    "; use a resolution of at least " + number(coarsest_refused * 1.01));
  }
}

std::shared_ptr<const HarmonicSolution> solve_harmonic(const Cage& cage, double resolution,
                                                       const HarmonicMeshSizes& sizes, int threads,
                                                       Progress* progress) {
  check_harmonic_resolution(cage, resolution);
  auto s = std::make_shared<HarmonicSolution>();
  // Mesh in normalised coordinates (centre at the origin, unit diagonal) so
  // that CGAL's constructions behave alike at every cage scale.
  s->centre = 0.5 * (cage.V.colwise().minCoeff() + cage.V.colwise().maxCoeff());
  s->diagonal = (cage.V.colwise().maxCoeff() - cage.V.colwise().minCoeff()).norm();
  report(progress, kStage, 0.0);
  check_cancelled(progress, kStage);
  const auto mesh_start = Clock::now();
  std::vector<int> dimension;
  {
    const C3t3 c3t3 = mesh_cage_interior(cage, *s, resolution, sizes, progress);
    dimension = copy_triangulation(c3t3, *s);
  }
  s->mesh_seconds = seconds_since(mesh_start);
  report(progress, kStage, 0.4);
  check_cancelled(progress, kStage);
  const auto solve_start = Clock::now();
  solve_on_mesh(cage, dimension, threads, progress, *s);
  if (s->num_tetrahedra == 0) {
    throw Error(ErrorKind::NumericalFailure, "harmonic coordinates: the cage interior mesh is empty");
  }
  s->solve_seconds = seconds_since(solve_start);
  report(progress, kStage, 0.7);
  build_walk_grid(*s, progress);
  return s;
}

namespace {

// The last kCacheSize solved cages. A cage being built holds its entry's
// mutex, so that a second caller for the same cage waits for it instead of
// meshing it again; a failed or cancelled build leaves the entry empty.
struct CacheEntry {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  double resolution = 0;
  std::timed_mutex building;
  std::shared_ptr<const HarmonicSolution> solution;  // guarded by building
};

constexpr std::size_t kCacheSize = 2;

struct Cache {
  std::mutex mutex;
  std::deque<std::shared_ptr<CacheEntry>> entries;  // most recently used first
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

std::shared_ptr<const HarmonicSolution> cached_harmonic_solution(const Cage& cage, double resolution,
                                                                 int threads, Progress* progress,
                                                                 bool* hit) {
  check_harmonic_resolution(cage, resolution);
  std::shared_ptr<CacheEntry> entry;
  {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    // The data itself is compared, not a hash of it.
    auto it = std::find_if(c.entries.begin(), c.entries.end(), [&](const std::shared_ptr<CacheEntry>& e) {
      return e->resolution == resolution && e->V.rows() == cage.V.rows() && e->F.rows() == cage.F.rows() &&
             e->V == cage.V && e->F == cage.F;
    });
    if (it != c.entries.end()) {
      entry = *it;
      c.entries.erase(it);
    } else {
      entry = std::make_shared<CacheEntry>();
      entry->V = cage.V, entry->F = cage.F, entry->resolution = resolution;
    }
    c.entries.push_front(entry);
    if (c.entries.size() > kCacheSize) c.entries.pop_back();
  }
  std::unique_lock<std::timed_mutex> building(entry->building, std::defer_lock);
  while (!building.try_lock_for(std::chrono::milliseconds(20))) check_cancelled(progress, kStage);
  if (hit) *hit = entry->solution != nullptr;
  if (!entry->solution) {
    try {
      entry->solution = solve_harmonic(cage, resolution, default_harmonic_mesh_sizes(), threads, progress);
    } catch (...) {
      Cache& c = cache();
      std::lock_guard<std::mutex> lock(c.mutex);
      c.entries.erase(std::remove(c.entries.begin(), c.entries.end(), entry), c.entries.end());
      throw;
    }
  }
  return entry->solution;
}

Eigen::MatrixXd interpolate_harmonic(const HarmonicSolution& s, const Eigen::MatrixX3d& P, int threads,
                                     Progress* progress) {
  const int n = static_cast<int>(P.rows());
  const int nc = static_cast<int>(s.U.cols());
  Eigen::MatrixXd phi(n, nc);
  parallel_over_points(n, threads, progress, kInterpolationStage, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      const Eigen::Vector3d x = ((P.row(p) - s.centre) / s.diagonal).transpose();
      int last = 0;
      int c = walk(s, x, grid_start(s, x), last);
      if (c < 0) c = scan_cells(s, x);
      Eigen::Vector3d y = x;
      if (c < 0) c = nearest_boundary_point(s, x, y);
      const std::array<double, 4> l = cell_barycentric(s, c, y);
      const auto& t = s.cells[c];
      for (int j = 0; j < nc; ++j) {
        phi(p, j) = l[0] * s.U(t[0], j) + l[1] * s.U(t[1], j) + l[2] * s.U(t[2], j) + l[3] * s.U(t[3], j);
      }
    }
  });
  return phi;
}

CageCoordinates harmonic_coordinates(const Eigen::MatrixX3d& P, const Cage& cage,
                                     const CoordinateOptions& options, Progress* progress) {
  const auto start = Clock::now();
  bool hit = false;
  const std::shared_ptr<const HarmonicSolution> s =
      cached_harmonic_solution(cage, options.harmonic_resolution, options.threads, progress, &hit);
  CageCoordinates out;
  out.kind = CoordinateKind::Harmonic;
  out.phi = interpolate_harmonic(*s, P, options.threads, progress);
  const int n = static_cast<int>(P.rows());
  out.psi.resize(n, 0);
  const CageGeometry g = make_cage_geometry(cage);
  out.rest_face_normals.resize(g.num_faces, 3);
  for (int f = 0; f < g.num_faces; ++f) {
    out.rest_face_normals.row(f) << g.normals[f].x, g.normals[f].y, g.normals[f].z;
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
  out.harmonic_tetrahedra = s->num_tetrahedra;
  out.harmonic_mesh_vertices = s->num_mesh_vertices;
  out.harmonic_cache_hit = hit;
  out.harmonic_mesh_seconds = s->mesh_seconds;
  out.harmonic_solve_seconds = s->solve_seconds;
  out.harmonic_seconds = seconds_since(start);
  report(progress, kStage, 1.0);
  return out;
}

}  // namespace cagex::coords_internal

namespace cagex {

void clear_harmonic_cache() {
  coords_internal::Cache& c = coords_internal::cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  c.entries.clear();
}

}  // namespace cagex
