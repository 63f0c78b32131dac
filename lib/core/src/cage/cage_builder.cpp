// Cage construction (paper Sec. 3.2, Fig. 4-7): box, icosahedron, icospheres,
// and hull cages (convex hull, quadric edge collapse to a vertex budget,
// re-hulled, enlarged until every model point is inside with a margin).
// CGAL lives here (convex_hull_3, Surface_mesh_simplification) and in
// cage_checks.cpp; the interface is plain Eigen.
#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/shapes.h"

#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "cagex/mesh/error.h"
#include "cgal_surface.h"

namespace cagex {

namespace {
using cgal_internal::CgalMesh;
using cgal_internal::Kernel;
using cgal_internal::Point;

const char* const kStage = "cage";
constexpr Eigen::Index kPollPoints = 4096;  // points between polls of cancellation in loops over points

struct Box3 {
  Eigen::Vector3d lo, hi;
};

Box3 bounds(const std::vector<Eigen::MatrixX3d>& models) {
  Box3 b{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
         Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const auto& P : models) {
    if (P.rows() == 0) continue;
    b.lo = b.lo.cwiseMin(P.colwise().minCoeff().transpose());
    b.hi = b.hi.cwiseMax(P.colwise().maxCoeff().transpose());
  }
  return b;
}

Cage box_cage(const Box3& b, double margin) {
  const Eigen::Vector3d c = 0.5 * (b.lo + b.hi);
  Eigen::Vector3d h = 0.5 * (b.hi - b.lo);
  // A flat model still needs a box with volume.
  const double floor_h = std::max(1e-3 * h.maxCoeff(), 1e-300);
  h = h.cwiseMax(floor_h) * (1.0 + margin);
  Cage cage;
  cage.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    cage.V.row(i) << c.x() + ((i & 1) ? h.x() : -h.x()), c.y() + ((i & 2) ? h.y() : -h.y()),
        c.z() + ((i & 4) ? h.z() : -h.z());
  // Two counter-clockwise (seen from outside) triangles per side.
  cage.F.resize(12, 3);
  cage.F << 0, 2, 3, 0, 3, 1,  // z-
      4, 5, 7, 4, 7, 6,        // z+
      0, 1, 5, 0, 5, 4,        // y-
      2, 6, 7, 2, 7, 3,        // y+
      0, 4, 6, 0, 6, 2,        // x-
      1, 3, 7, 1, 7, 5;        // x+
  return cage;
}

// Unit icosahedron, subdivided `levels` times with vertices pushed to the sphere.
Cage icosphere_cage(int levels) {
  TriangleMesh sphere = icosphere(levels);
  Cage cage;
  cage.V = std::move(sphere.V);
  cage.F = std::move(sphere.F);
  return cage;
}

// Smallest s such that every point lies in the convex cage scaled by s about
// c: point p is inside iff n_f . (p - c) <= s d_f for every face plane.
double containing_scale(const Cage& cage, const Eigen::Vector3d& c, const std::vector<Eigen::MatrixX3d>& models) {
  const Eigen::Index Fc = cage.F.rows();
  Eigen::MatrixX3d N(Fc, 3);
  Eigen::VectorXd d(Fc);
  for (Eigen::Index f = 0; f < Fc; ++f) {
    const Eigen::Vector3d a = cage.V.row(cage.F(f, 0)), b = cage.V.row(cage.F(f, 1)), e = cage.V.row(cage.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(e - a).normalized();
    N.row(f) = n.transpose();
    d(f) = n.dot(a - c);
    if (!(d(f) > 0)) throw Error(ErrorKind::InvalidCage, "cage: the centre is not inside the convex cage");
  }
  // Planes scaled so that the test is n_f . (p - c) <= s: one pass, no N by Fc matrix.
  for (Eigen::Index f = 0; f < Fc; ++f) N.row(f) /= d(f);
  double s = 0.0;
  for (const auto& P : models)
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Eigen::RowVector3d q = P.row(i) - c.transpose();
      for (Eigen::Index f = 0; f < Fc; ++f) s = std::max(s, N(f, 0) * q.x() + N(f, 1) * q.y() + N(f, 2) * q.z());
    }
  return s;
}

void scale_about(Cage& cage, const Eigen::Vector3d& c, double s) {
  cage.V = ((cage.V.rowwise() - c.transpose()) * s).rowwise() + c.transpose();
}

Cage from_cgal(const CgalMesh& m) {
  Cage cage;
  std::map<CgalMesh::Vertex_index, int> id;
  cage.V.resize(static_cast<Eigen::Index>(m.number_of_vertices()), 3);
  int n = 0;
  for (auto v : m.vertices()) {
    const Point& p = m.point(v);
    cage.V.row(n) << p.x(), p.y(), p.z();
    id[v] = n++;
  }
  cage.F.resize(static_cast<Eigen::Index>(m.number_of_faces()), 3);
  int f = 0;
  for (auto face : m.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(face), m)) {
      if (k < 3) cage.F(f, k) = id[v];
      ++k;
    }
    if (k != 3) throw Error(ErrorKind::InvalidCage, "cage: convex hull face with " + std::to_string(k) + " vertices");
    ++f;
  }
  return cage;
}

// The same cage with its vertices in lexicographic order and its faces (each
// rotated to start at its smallest index) sorted. convex_hull_3 returns the
// hull's vertices and faces in an order that depends on memory addresses, so
// on what other threads allocated meanwhile; the cage, and everything the
// quadric simplification does with it, must not.
Cage canonical(const Cage& in) {
  const Eigen::Index n = in.V.rows();
  std::vector<int> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::make_tuple(in.V(a, 0), in.V(a, 1), in.V(a, 2)) < std::make_tuple(in.V(b, 0), in.V(b, 1), in.V(b, 2));
  });
  std::vector<int> new_index(static_cast<std::size_t>(n));
  Cage out;
  out.V.resize(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    out.V.row(k) = in.V.row(order[static_cast<std::size_t>(k)]);
    new_index[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = static_cast<int>(k);
  }
  std::vector<std::array<int, 3>> faces;
  for (Eigen::Index f = 0; f < in.F.rows(); ++f) {
    std::array<int, 3> t = {new_index[in.F(f, 0)], new_index[in.F(f, 1)], new_index[in.F(f, 2)]};
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());  // keeps the orientation
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    out.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return out;
}

Cage hull_of(const std::vector<Point>& points) {
  CgalMesh hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  if (hull.number_of_faces() < 4 || !CGAL::is_triangle_mesh(hull))
    throw Error(ErrorKind::InvalidCage, "cage: the points are coplanar, their convex hull has no volume");
  return canonical(from_cgal(hull));
}

// The points that can be vertices of the convex hull of all models
// (Akl-Toussaint): the extreme points in 26 directions span a polytope inside
// the hull; points strictly inside it (by a margin far above rounding) cannot
// be hull vertices and are dropped. Exact duplicates (S0 and T0 are often the
// same model) are dropped too, keeping the first: they only cost the hull
// exact fallbacks. The input order of the kept points is preserved.
// coplanar: the most points that share one of the 26 extreme planes exactly
// (a cylinder's cap, a box's flat side).
std::vector<Point> hull_candidates(const std::vector<Eigen::MatrixX3d>& models, const Progress* progress,
                                   int& coplanar) {
  std::vector<Eigen::Vector3d> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) dirs.emplace_back(Eigen::Vector3d(x, y, z).normalized());
  std::vector<double> best(dirs.size(), -std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector3d> extreme(dirs.size());
  double extent = 0.0;
  for (const auto& P : models)
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      if (i % kPollPoints == 0) check_cancelled(progress, kStage);
      const Eigen::Vector3d p = P.row(i).transpose();
      extent = std::max(extent, p.cwiseAbs().maxCoeff());
      for (std::size_t d = 0; d < dirs.size(); ++d) {
        const double h = dirs[d].dot(p);
        if (h > best[d]) best[d] = h, extreme[d] = p;
      }
    }
  std::vector<int> ties(dirs.size(), 0);
  for (const auto& P : models)
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      if (i % kPollPoints == 0) check_cancelled(progress, kStage);
      const Eigen::Vector3d p = P.row(i).transpose();
      for (std::size_t d = 0; d < dirs.size(); ++d) ties[d] += dirs[d].dot(p) == best[d];
    }
  coplanar = *std::max_element(ties.begin(), ties.end());
  std::vector<Point> all;
  auto collect_all = [&] {
    for (const auto& P : models)
      for (Eigen::Index i = 0; i < P.rows(); ++i) all.emplace_back(P(i, 0), P(i, 1), P(i, 2));
  };
  std::vector<Point> seeds;
  for (const auto& e : extreme) seeds.emplace_back(e.x(), e.y(), e.z());
  CgalMesh inner;
  CGAL::convex_hull_3(seeds.begin(), seeds.end(), inner);
  if (inner.number_of_faces() < 4 || !CGAL::is_triangle_mesh(inner)) {
    collect_all();  // flat extreme set: no filter
    return all;
  }
  const Cage poly = from_cgal(inner);
  std::vector<Eigen::Vector3d> n(static_cast<std::size_t>(poly.F.rows()));
  std::vector<double> off(n.size());
  for (Eigen::Index f = 0; f < poly.F.rows(); ++f) {
    const Eigen::Vector3d a = poly.V.row(poly.F(f, 0)), b = poly.V.row(poly.F(f, 1)), c = poly.V.row(poly.F(f, 2));
    n[f] = (b - a).cross(c - a).normalized();
    off[f] = n[f].dot(a);
  }
  // Rounding of n.p is a few ulps of the coordinates' magnitude.
  const double margin = 1e-9 * std::max(extent, 1e-300);
  std::vector<Point> kept;
  std::set<std::array<double, 3>> seen;
  for (const auto& P : models)
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      if (i % kPollPoints == 0) check_cancelled(progress, kStage);
      const Eigen::Vector3d p = P.row(i).transpose();
      bool inside = true;
      for (std::size_t f = 0; f < n.size() && inside; ++f) inside = n[f].dot(p) < off[f] - margin;
      if (!inside && seen.insert({p.x(), p.y(), p.z()}).second) kept.emplace_back(p.x(), p.y(), p.z());
    }
  return kept;
}

// CGAL's convex_hull_3 and the edge collapse are about quadratic on many
// exactly co-planar points (a cylinder's rims, each in the plane of every
// face of its cap): 4000 rim points took 2.8 s, 20000 more than 100 s
// (profile: a third in the hull's visible-set search and scan, most of the
// rest in the collapse's neighbour updates); and a flat cap's triangulation
// is not unique (with 1024 of the rim points as they are, two calls gave two
// cages). When more than kMaxCoplanar candidates share an extreme plane, at
// most kMaxHullPoints (or 16 per cage vertex) of them, moved into general
// position, go into the hull. Other inputs (measured: 1000 to 10000
// candidates for the shared models, at most 2 on one extreme plane) keep
// the exact hull and give the same cages as before.
constexpr int kMaxCoplanar = 64;
constexpr int kMaxHullPoints = 1024;

// Fibonacci-sphere directions, the same on every run.
std::vector<Eigen::Vector3d> sphere_directions(int count) {
  std::vector<Eigen::Vector3d> dirs(static_cast<std::size_t>(count));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count, r = std::sqrt(std::max(0.0, 1.0 - z * z));
    dirs[static_cast<std::size_t>(i)] = Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return dirs;
}

// A bounded subset of many hull candidates: the extreme point in each of
// `count` directions (the first one on ties), in input order, each moved by
// a pseudo-random offset of 1e-9 of the points' size (a hash of its rank: the
// same on every run). Its hull lies inside the candidates' hull up to the
// offsets and approaches it as count grows (the missed cap between
// directions 0.1 rad apart is about 0.2 % of the size deep); the cage is
// enlarged afterwards until it contains every original point anyway. The
// offsets put co-planar points (a cylinder's caps) in general position: their
// hull is then unique, where convex_hull_3 triangulates a flat cap in an
// order that follows memory addresses, so the cage would change from call to
// call. Empty when the points are flat (thinner than 100 times the offsets),
// which the offsets would otherwise hide.
std::vector<Point> extreme_points(const std::vector<Point>& points, int count, const Progress* progress) {
  const std::vector<Eigen::Vector3d> dirs = sphere_directions(count);
  std::vector<double> best(dirs.size(), -std::numeric_limits<double>::infinity());
  std::vector<std::size_t> arg(dirs.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i % kPollPoints == 0) check_cancelled(progress, kStage);
    const Eigen::Vector3d p(points[i].x(), points[i].y(), points[i].z());
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      const double h = dirs[d].dot(p);
      if (h > best[d]) best[d] = h, arg[d] = i;
    }
  }
  std::sort(arg.begin(), arg.end());
  arg.erase(std::unique(arg.begin(), arg.end()), arg.end());
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(arg.size()), 3);
  for (std::size_t k = 0; k < arg.size(); ++k)
    P.row(static_cast<Eigen::Index>(k)) << points[arg[k]].x(), points[arg[k]].y(), points[arg[k]].z();
  const double size = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
  const double offset = std::max(1e-9 * size, 1e-14 * P.cwiseAbs().maxCoeff());
  const Eigen::MatrixX3d centred = P.rowwise() - P.colwise().mean();
  const Eigen::Vector3d normal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(centred.transpose() * centred).eigenvectors().col(0);
  const Eigen::VectorXd height = centred * normal;
  if (!(height.maxCoeff() - height.minCoeff() > 100.0 * offset)) return {};
  auto jitter = [](std::uint64_t x) {  // splitmix64, mapped to [-1, 1)
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return static_cast<double>(x >> 11) * 0x1.0p-52 - 1.0;
  };
  std::vector<Point> kept;
  kept.reserve(arg.size());
  for (std::size_t k = 0; k < arg.size(); ++k) {
    const Point& p = points[arg[k]];
    kept.emplace_back(p.x() + offset * jitter(3 * k), p.y() + offset * jitter(3 * k + 1),
                      p.z() + offset * jitter(3 * k + 2));
  }
  return kept;
}

// Thrown by the collapse's visitor when most selected edges cannot be
// collapsed.
struct CollapseStalled {};

// The quadric simplification's visitor: polls cancellation every 64 selected
// edges, and gives up (CollapseStalled) when fewer than one selected edge in
// 8 collapses. On hulls of nearly co-planar points (a tilted cylinder's
// caps, slivers that any collapse would fold) none does: 20000 rim points
// selected all 60000 edges in 2.4 s, collapsed none and kept every vertex.
// The shared models' hulls collapse every edge selected but the last.
struct CancellableCollapse : CGAL::Surface_mesh_simplification::Edge_collapse_visitor_base<CgalMesh> {
  explicit CancellableCollapse(const Progress* p) : progress(p) {}
  void OnSelected(const Profile&, const boost::optional<FT>&, size_type, size_type) {
    if (++selected % 64 == 0) check_cancelled(progress, kStage);
    if (selected > 8 * (collapsed + 32)) throw CollapseStalled{};
  }
  void OnCollapsed(const Profile&, const vertex_descriptor&) { ++collapsed; }
  const Progress* progress;
  std::size_t selected = 0, collapsed = 0;
};

Cage hull_cage(const std::vector<Eigen::MatrixX3d>& models, int budget, Progress* progress) {
  int coplanar = 0;
  const std::vector<Point> candidates = hull_candidates(models, progress, coplanar);
  const int max_points = std::max(kMaxHullPoints, 16 * budget);
  const std::vector<Point> points = coplanar > kMaxCoplanar && static_cast<int>(candidates.size()) > max_points
                                        ? extreme_points(candidates, max_points, progress)
                                        : candidates;
  if (points.empty()) throw Error(ErrorKind::InvalidCage, "cage: the models are flat, their convex hull has no volume");
  check_cancelled(progress, kStage);
  CgalMesh first;
  CGAL::convex_hull_3(points.begin(), points.end(), first);
  if (first.number_of_faces() < 4)
    throw Error(ErrorKind::InvalidCage, "cage: the models are flat, their convex hull has no volume");
  const Cage canonical_hull = canonical(from_cgal(first));
  CgalMesh hull = cgal_internal::to_cgal(canonical_hull.V, canonical_hull.F);
  report(progress, kStage, 0.3);
  check_cancelled(progress, kStage);
  bool stalled = false;
  if (static_cast<int>(hull.number_of_vertices()) > budget) {
    // Quadric error metrics (Garland and Heckbert 1997) on the hull surface.
    // A closed genus-0 triangle mesh with V vertices has 3V - 6 edges.
    namespace SMS = CGAL::Surface_mesh_simplification;
    SMS::Count_stop_predicate<CgalMesh> stop(static_cast<std::size_t>(3 * budget - 6));
    SMS::GarlandHeckbert_plane_policies<CgalMesh, Kernel> policies(hull);
    try {
      SMS::edge_collapse(hull, stop,
                         CGAL::parameters::get_cost(policies.get_cost())
                             .get_placement(policies.get_placement())
                             .visitor(CancellableCollapse(progress)));
    } catch (const CollapseStalled&) {
      stalled = true;
    }
    if (!stalled) hull.collect_garbage();
  }
  report(progress, kStage, 0.6);
  check_cancelled(progress, kStage);
  Cage cage;
  if (!stalled) {
    std::vector<Point> reduced;
    for (auto v : hull.vertices()) reduced.push_back(hull.point(v));
    cage = hull_of(reduced);
  }
  // When the collapse stalled or still left more than the budget: the hull
  // of the extreme points in `budget` directions (at most budget vertices).
  if (stalled || cage.num_vertices() > budget) {
    const std::vector<Point> extremes = extreme_points(candidates, budget, progress);
    if (extremes.empty()) throw Error(ErrorKind::InvalidCage, "cage: the models are flat, their convex hull has no volume");
    cage = hull_of(extremes);
  }
  return cage;
}

// Volume centroid of a closed outward triangle mesh (strictly inside when convex).
Eigen::Vector3d volume_centroid(const Cage& cage) {
  Eigen::Vector3d o = cage.V.colwise().mean().transpose(), acc = Eigen::Vector3d::Zero();
  double vol = 0.0;
  for (Eigen::Index f = 0; f < cage.F.rows(); ++f) {
    const Eigen::Vector3d a = cage.V.row(cage.F(f, 0)).transpose() - o, b = cage.V.row(cage.F(f, 1)).transpose() - o,
                          c = cage.V.row(cage.F(f, 2)).transpose() - o;
    const double v = a.dot(b.cross(c)) / 6.0;
    vol += v;
    acc += v * (a + b + c) / 4.0;
  }
  return vol > 0 ? Eigen::Vector3d(o + acc / vol) : o;
}

}  // namespace

const char* to_string(CageKind kind) { return enum_name(kCageKindNames, kind); }
CageKind cage_kind_from_string(const std::string& s) { return enum_from_name(kCageKindNames, s, "cage kind"); }

double signed_volume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  const Eigen::Vector3d o = V.rows() ? Eigen::Vector3d(V.colwise().mean().transpose()) : Eigen::Vector3d::Zero();
  double vol = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - o, b = V.row(F(f, 1)).transpose() - o,
                          c = V.row(F(f, 2)).transpose() - o;
    vol += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

Cage build_cage(const std::vector<Eigen::MatrixX3d>& models, const CageOptions& options, CageReport* report_out,
                Progress* progress) {
  std::size_t total = 0;
  for (const auto& P : models) total += static_cast<std::size_t>(P.rows());
  if (models.empty() || total == 0) throw Error(ErrorKind::InvalidArgument, "cage: no model points to enclose");
  if (!(options.margin >= 0.0) || !std::isfinite(options.margin))
    throw Error(ErrorKind::InvalidArgument, "cage: margin must be >= 0, got " + std::to_string(options.margin));
  report(progress, kStage, 0.0);
  CageReport rep;
  Cage cage;
  // Convex cages scaled to contain every point with a margin enclose them by
  // construction: n_f . (p - c) <= s_max d_f for every face, and the cage is
  // scaled by s_max (1 + margin), so every point is strictly inside with a
  // relative gap of margin, far above rounding. Then the exact point-in-cage
  // test below can be skipped.
  bool encloses_by_construction = false;
  constexpr double kProvenMargin = 1e-6;
  const Box3 b = bounds(models);
  const Eigen::Vector3d centre = 0.5 * (b.lo + b.hi);
  switch (options.kind) {
    case CageKind::Box:
      cage = box_cage(b, options.margin);
      break;
    case CageKind::Icosahedron:
    case CageKind::Sphere42:
    case CageKind::Sphere162: {
      cage = icosphere_cage(options.kind == CageKind::Icosahedron ? 0 : options.kind == CageKind::Sphere42 ? 1 : 2);
      cage.V = cage.V.rowwise() + centre.transpose();
      rep.scale = containing_scale(cage, centre, models) * (1.0 + options.margin);
      if (!(rep.scale > 0)) rep.scale = 1.0;
      else encloses_by_construction = options.margin >= kProvenMargin;
      scale_about(cage, centre, rep.scale);
      break;
    }
    case CageKind::Custom:
    case CageKind::Joint: {
      if (options.vertex_budget < 4)
        throw Error(ErrorKind::InvalidArgument,
                    "cage: vertex budget must be at least 4, got " + std::to_string(options.vertex_budget));
      const std::vector<Eigen::MatrixX3d> shape =
          options.kind == CageKind::Custom ? std::vector<Eigen::MatrixX3d>{models[0]} : models;
      cage = hull_cage(shape, options.vertex_budget, progress);
      const Eigen::Vector3d c = volume_centroid(cage);
      // Enlarge so that every model point (all models, not just the shape's)
      // is inside, then by the margin.
      rep.scale = std::max(1.0, containing_scale(cage, c, models)) * (1.0 + options.margin);
      scale_about(cage, c, rep.scale);
      encloses_by_construction = options.margin >= kProvenMargin;
      break;
    }
    case CageKind::File:
      cage = read_cage_file(options.file, &rep.flipped_orientation);
      if (rep.flipped_orientation)
        rep.warnings.push_back(options.file.string() + ": cage faces were inward oriented and have been reversed");
      break;
  }
  check_cancelled(progress, kStage);
  check_cage(cage, options.kind == CageKind::File ? options.file.string() : std::string("cage"));
  report(progress, kStage, 0.8);
  rep.num_vertices = cage.num_vertices();
  rep.num_faces = cage.num_faces();
  rep.self_intersecting_pairs = count_self_intersections(cage.V, cage.F);
  if (rep.self_intersecting_pairs > 0)
    rep.warnings.push_back(std::to_string(rep.self_intersecting_pairs) +
                           " pairs of cage triangles intersect each other");
  for (std::size_t k = 0; k < models.size(); ++k) {
    check_cancelled(progress, kStage);
    const int out =
        encloses_by_construction ? 0 : static_cast<int>(points_outside(cage.V, cage.F, models[k]).size());
    // Reported per point set by the coordinates stage, which knows what the
    // coordinate kind does outside (pipeline.h, outside_warnings).
    rep.outside.push_back(out);
  }
  report(progress, kStage, 1.0);
  if (report_out) *report_out = rep;
  return cage;
}

}  // namespace cagex
