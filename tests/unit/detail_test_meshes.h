// Procedural meshes for the tests of cagex_detail (Laplacians, detail
// optimisation, interpolation): made here, never read from files.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "cagex/mesh/mesh.h"
#include "test_meshes.h"

namespace cagex::test {

// icosphere(levels) and quad_torus(nu, nv): from test_meshes.h.

// Open planar quad grid in z = 0 on [0, nx] x [0, ny] (unit cells), interior
// vertices jittered in the plane by up to `jitter` cell sizes.
inline SurfaceMesh quad_grid(int nx, int ny, double jitter = 0.0, unsigned seed = 1) {
  SurfaceMesh mesh;
  mesh.V.resize((nx + 1) * (ny + 1), 3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool interior = i > 0 && j > 0 && i < nx && j < ny;
      mesh.V.row(j * (nx + 1) + i) << i + (interior ? u(rng) : 0.0), j + (interior ? u(rng) : 0.0), 0.0;
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i;
      mesh.add_face({a, a + 1, a + nx + 2, a + nx + 1});
    }
  return mesh;
}

// Open triangulated disc of radius 1 in z = 0: a centre and `rings` rings of
// 6 k vertices each.
inline SurfaceMesh open_disc(int rings) {
  std::vector<Eigen::Vector3d> V = {{0, 0, 0}};
  std::vector<std::vector<int>> ring_ids = {{0}};
  for (int k = 1; k <= rings; ++k) {
    std::vector<int> ids;
    for (int i = 0; i < 6 * k; ++i) {
      const double a = 2 * M_PI * i / (6 * k), rad = double(k) / rings;
      ids.push_back(static_cast<int>(V.size()));
      V.push_back({rad * std::cos(a), rad * std::sin(a), 0});
    }
    ring_ids.push_back(ids);
  }
  SurfaceMesh mesh;
  mesh.V.resize(static_cast<int>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) mesh.V.row(static_cast<int>(i)) = V[i].transpose();
  for (int k = 1; k <= rings; ++k) {
    const auto& in = ring_ids[k - 1];
    const auto& out = ring_ids[k];
    const int no = static_cast<int>(out.size()), ni = static_cast<int>(in.size());
    // Walk the outer ring; each outer edge makes one triangle with the inner ring.
    int j = 0;
    for (int i = 0; i < no; ++i) {
      const int inner = in[(j) % ni];
      mesh.add_face({inner, out[i], out[(i + 1) % no]});
      // Advance the inner index at corners of the hexagon (every k steps).
      if (k > 1 && (i + 1) % k != 0) {
        mesh.add_face({inner, out[(i + 1) % no], in[(j + 1) % ni]});
        ++j;
      }
    }
  }
  return mesh;
}

// Open tube along x of length `length`, radius `radius`, nl by nc quads.
inline SurfaceMesh quad_tube(int nl, int nc, double length = 4.0, double radius = 0.5) {
  SurfaceMesh mesh;
  mesh.V.resize((nl + 1) * nc, 3);
  for (int i = 0; i <= nl; ++i)
    for (int j = 0; j < nc; ++j) {
      const double a = 2 * M_PI * j / nc;
      mesh.V.row(i * nc + j) << length * i / nl, radius * std::cos(a), radius * std::sin(a);
    }
  for (int i = 0; i < nl; ++i)
    for (int j = 0; j < nc; ++j) {
      const int a = i * nc + j, b = i * nc + (j + 1) % nc;
      mesh.add_face({a, b, b + nc, a + nc});
    }
  return mesh;
}

// Bends a mesh lying along x in [0, length] into a circular arc of total
// angle `angle` in the x-y plane (a non-rigid, nearly isometric pose change).
inline Eigen::MatrixX3d bend_along_x(const Eigen::MatrixX3d& V, double length, double angle) {
  Eigen::MatrixX3d B = V;
  const double R = length / angle;
  for (int i = 0; i < V.rows(); ++i) {
    const double phi = V(i, 0) / R, rad = R - V(i, 1);
    B.row(i) << rad * std::sin(phi), R - rad * std::cos(phi), V(i, 2);
  }
  return B;
}

// Triangulated copy (fan), the same vertices.
inline SurfaceMesh triangulated(const SurfaceMesh& mesh) {
  return SurfaceMesh::from_triangles(mesh.V, triangulate(mesh));
}

// Two meshes side by side as one mesh with two components.
inline SurfaceMesh disjoint_union(const SurfaceMesh& a, const SurfaceMesh& b, const Eigen::RowVector3d& shift) {
  SurfaceMesh m;
  m.V.resize(a.num_vertices() + b.num_vertices(), 3);
  m.V.topRows(a.num_vertices()) = a.V;
  m.V.bottomRows(b.num_vertices()) = b.V.rowwise() + shift;
  for (int f = 0; f < a.num_faces(); ++f) m.add_face(std::vector<int>(a.face(f).begin(), a.face(f).end()));
  for (int f = 0; f < b.num_faces(); ++f) {
    std::vector<int> face(b.face(f).begin(), b.face(f).end());
    for (int& v : face) v += a.num_vertices();
    m.add_face(face);
  }
  return m;
}

}  // namespace cagex::test
