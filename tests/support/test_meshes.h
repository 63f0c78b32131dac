// Procedural meshes shared by the unit, filter and render tests (no files needed).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <vector>

#include "cagex/mesh/mesh.h"
#include "cagex/mesh/shapes.h"

namespace cagex::test {

// Icosphere of radius r (cagex/mesh/shapes.h): 10 * 4^levels + 2 vertices.
inline SurfaceMesh icosphere(int levels, double r = 1.0) {
  const TriangleMesh sphere = cagex::icosphere(levels);
  return SurfaceMesh::from_triangles(r * sphere.V, sphere.F);
}

// An ellipsoid (semi-axes 2, 1, 0.7) with a few smooth bumps: curvature of
// both signs, clear principal axes.
inline SurfaceMesh bumpy_ellipsoid(int levels = 4) {
  SurfaceMesh m = icosphere(levels, 1.0);
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Eigen::Vector3d u = m.V.row(v).transpose();
    const double bump = 1.0 + 0.12 * std::sin(5.0 * u.x()) * std::cos(4.0 * u.y() + 1.0);
    m.V.row(v) << 2.0 * bump * u.x(), 1.0 * bump * u.y(), 0.7 * bump * u.z();
  }
  return m;
}

// A regular n x n grid of quads in the plane z = 0 over [0,1]^2.
inline SurfaceMesh quad_grid(int n) {
  SurfaceMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.row(j * (n + 1) + i) << double(i) / n, double(j) / n, 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.add_face({a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

// A closed torus of quads (major radius R along x-y, minor radius r).
inline SurfaceMesh quad_torus(int nu, int nv, double R = 1.0, double r = 0.35) {
  SurfaceMesh m;
  m.V.resize(nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * M_PI * i / nu, b = 2 * M_PI * j / nv;
      m.V.row(i * nv + j) << (R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a),
          r * std::sin(b);
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int i1 = (i + 1) % nu, j1 = (j + 1) % nv;
      m.add_face({i * nv + j, i1 * nv + j, i1 * nv + j1, i * nv + j1});
    }
  return m;
}

// Rows of V mapped by x -> A x + t.
// A closed cylinder of n quads around, radius 1, height h, capped by two
// n-gons (a CAD-style mesh: with n in the thousands, the caps are the huge
// polygons that made quadratic per-face work show).
inline SurfaceMesh capped_cylinder(int n, double h = 1.0) {
  SurfaceMesh m;
  m.V.resize(2 * n, 3);
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      m.V.row(z * n + i) << std::cos(a), std::sin(a), z * h;
    }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.add_face({i, j, n + j, n + i});
  }
  std::vector<int> bottom, top;
  for (int i = 0; i < n; ++i) bottom.push_back(n - 1 - i), top.push_back(n + i);
  m.add_face(bottom);
  m.add_face(top);
  return m;
}

inline SurfaceMesh moved(const SurfaceMesh& m, const Eigen::Matrix3d& A, const Eigen::Vector3d& t) {
  SurfaceMesh out = m;
  out.V = (m.V * A.transpose()).rowwise() + t.transpose();
  return out;
}

// Bend about the z axis: x runs along an arc of the given radius, so the
// inside of the bend is compressed and the outside stretched.
inline SurfaceMesh bent(const SurfaceMesh& m, double radius) {
  SurfaceMesh out = m;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double x = m.V(v, 0), y = m.V(v, 1);
    const double a = x / radius, rr = radius - y;
    out.V.row(v) << rr * std::sin(a), radius - rr * std::cos(a), m.V(v, 2);
  }
  return out;
}

}  // namespace cagex::test
