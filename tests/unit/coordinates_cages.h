// Procedural cages and point sets for the cage-coordinate tests and benchmarks:
// box, icosahedron, subdivided icospheres, an extruded L (non-convex).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/shapes.h"

namespace cagex::test {

inline Cage make_cage(const std::vector<Eigen::RowVector3d>& V, const std::vector<std::array<int, 3>>& F) {
  Cage c;
  c.V.resize(static_cast<int>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) c.V.row(static_cast<int>(i)) = V[i];
  c.F.resize(static_cast<int>(F.size()), 3);
  for (std::size_t f = 0; f < F.size(); ++f) {
    for (int k = 0; k < 3; ++k) c.F(static_cast<int>(f), k) = F[f][k];
  }
  return c;
}

// Convex cage around the origin: orient each face outward.
inline void orient_outward_convex(Cage& c) {
  const Eigen::RowVector3d centre = c.V.colwise().mean();
  for (int f = 0; f < c.F.rows(); ++f) {
    const Eigen::RowVector3d a = c.V.row(c.F(f, 0)), b = c.V.row(c.F(f, 1)), d = c.V.row(c.F(f, 2));
    if ((b - a).cross(d - a).dot(a - centre) < 0) std::swap(c.F(f, 1), c.F(f, 2));
  }
}

// Axis-aligned box [lo, hi], 8 vertices, 12 outward triangles.
inline Cage box_cage(const Eigen::RowVector3d& lo, const Eigen::RowVector3d& hi) {
  std::vector<Eigen::RowVector3d> V;
  for (int i = 0; i < 8; ++i) {
    V.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  const std::vector<std::array<int, 3>> F = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},  // z
                                             {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},  // y
                                             {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}}; // x
  Cage c = make_cage(V, F);
  orient_outward_convex(c);
  return c;
}

// Icosahedron (12 vertices) or icosphere with subdivisions (42, 162, ...
// vertices) of the given radius and centre.
inline Cage icosphere_cage(int subdivisions, double radius = 1.0,
                           const Eigen::RowVector3d& centre = Eigen::RowVector3d::Zero()) {
  const TriangleMesh sphere = cagex::icosphere(subdivisions);  // cagex/mesh/shapes.h
  Cage c;
  c.V = (sphere.V * radius).rowwise() + centre;
  c.F = sphere.F;
  return c;
}

// Non-convex cage: the L-shaped polygon (0,0) (2,0) (2,1) (1,1) (1,2) (0,2)
// extruded over z in [0, 1]; 12 vertices, 20 faces.
inline Cage l_shape_cage() {
  const double P[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  std::vector<Eigen::RowVector3d> V;
  for (int z = 0; z < 2; ++z) {
    for (const auto& p : P) V.emplace_back(p[0], p[1], z);
  }
  // Cap triangulation: a fan from the reflex corner 3.
  const std::vector<std::array<int, 3>> cap = {{3, 4, 5}, {3, 5, 0}, {3, 0, 1}, {3, 1, 2}};
  std::vector<std::array<int, 3>> F;
  for (const auto& t : cap) {
    F.push_back({t[0] + 6, t[1] + 6, t[2] + 6});  // top, normal +z
    F.push_back({t[0], t[2], t[1]});              // bottom, normal -z
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    F.push_back({i, j, j + 6});
    F.push_back({i, j + 6, i + 6});
  }
  return make_cage(V, F);
}

// Signed distance-free inside test for the tests: winding number > 0.5.
inline std::vector<Eigen::RowVector3d> random_inside_points(const Cage& cage, int count, unsigned seed,
                                                            double min_rel_distance = 1e-3) {
  std::mt19937 rng(seed);
  const Eigen::RowVector3d lo = cage.V.colwise().minCoeff(), hi = cage.V.colwise().maxCoeff();
  const double diag = (hi - lo).norm();
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::RowVector3d> out;
  while (static_cast<int>(out.size()) < count) {
    Eigen::MatrixX3d p(1, 3);
    for (int k = 0; k < 3; ++k) p(0, k) = lo[k] + u(rng) * (hi[k] - lo[k]);
    if (winding_numbers(p, cage, 1)[0] < 0.5) continue;
    // Keep away from the surface so that "interior" means interior.
    bool near = false;
    for (int f = 0; f < cage.F.rows() && !near; ++f) {
      const Eigen::RowVector3d a = cage.V.row(cage.F(f, 0)), b = cage.V.row(cage.F(f, 1)),
                               c = cage.V.row(cage.F(f, 2));
      const Eigen::RowVector3d n = (b - a).cross(c - a).normalized();
      near = std::abs(n.dot(p.row(0) - a)) < min_rel_distance * diag &&
             (p.row(0) - (a + b + c) / 3).norm() < diag;
    }
    if (!near) out.push_back(p.row(0));
  }
  return out;
}

inline Eigen::MatrixX3d to_matrix(const std::vector<Eigen::RowVector3d>& pts) {
  Eigen::MatrixX3d P(static_cast<int>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) P.row(static_cast<int>(i)) = pts[i];
  return P;
}

}  // namespace cagex::test
