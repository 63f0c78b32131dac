// Cage validation and the per-cage precomputation shared by the coordinate
// kernels (unique edges, normals, in-plane edge normals).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cage_geometry.h"
#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"

namespace cagex {

namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw Error(ErrorKind::InvalidCage, name + ": " + what);
}

}  // namespace

void check_cage(const Cage& cage, const std::string& name) {
  const int nv = cage.num_vertices(), nf = cage.num_faces();
  if (nv < 4 || nf < 4) {
    fail(name, "a closed cage needs at least 4 vertices and 4 faces, this one has " +
                   std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces");
  }
  for (int i = 0; i < nv; ++i) {
    if (!cage.V.row(i).allFinite()) fail(name, "vertex " + std::to_string(i) + " is not finite");
  }
  const double diag = bounding_box_diagonal(cage.V);
  if (!(diag > 0)) fail(name, "all vertices coincide");
  // Directed edges (a, b, face) sorted, to find open, non-manifold and
  // inconsistently oriented edges.
  struct Directed {
    int a, b, face;
  };
  std::vector<Directed> directed;
  directed.reserve(3 * nf);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = cage.F(f, k);
      if (i < 0 || i >= nv) {
        fail(name, "face " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
                       ", but the cage has " + std::to_string(nv) + " vertices");
      }
    }
    const int i = cage.F(f, 0), j = cage.F(f, 1), k = cage.F(f, 2);
    if (i == j || j == k || k == i) {
      fail(name, "face " + std::to_string(f) + " repeats a vertex (" + std::to_string(i) + ", " +
                     std::to_string(j) + ", " + std::to_string(k) + ")");
    }
    const Eigen::Vector3d n =
        (cage.V.row(j) - cage.V.row(i)).cross(cage.V.row(k) - cage.V.row(i)).transpose();
    if (n.norm() <= 1e-14 * diag * diag) {
      fail(name, "face " + std::to_string(f) + " is degenerate (zero area)");
    }
    directed.push_back({i, j, f});
    directed.push_back({j, k, f});
    directed.push_back({k, i, f});
  }
  auto less = [](const Directed& x, const Directed& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  };
  std::sort(directed.begin(), directed.end(), less);
  for (std::size_t e = 0; e + 1 < directed.size(); ++e) {
    if (directed[e].a == directed[e + 1].a && directed[e].b == directed[e + 1].b) {
      std::ostringstream os;
      os << "edge " << directed[e].a << "-" << directed[e].b << " is used in the same direction by faces "
         << directed[e].face << " and " << directed[e + 1].face
         << " (inconsistent orientation or non-manifold edge)";
      fail(name, os.str());
    }
  }
  for (const Directed& d : directed) {
    const Directed twin{d.b, d.a, -1};
    if (!std::binary_search(directed.begin(), directed.end(), twin, less)) {
      std::ostringstream os;
      os << "edge " << d.a << "-" << d.b << " of face " << d.face
         << " has no opposite face (the cage is open)";
      fail(name, os.str());
    }
  }
  // Signed volume (divergence theorem): positive for outward orientation.
  double volume = 0;
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = cage.V.row(cage.F(f, 0)), b = cage.V.row(cage.F(f, 1)),
                          c = cage.V.row(cage.F(f, 2));
    volume += a.dot(b.cross(c)) / 6.0;
  }
  if (volume <= 0) {
    fail(name, "faces are oriented inward (signed volume " + std::to_string(volume) +
                   " <= 0); reverse every face");
  }
}

namespace coords_internal {

CageGeometry make_cage_geometry(const Cage& cage) {
  CageGeometry g;
  g.num_vertices = cage.num_vertices();
  g.num_faces = cage.num_faces();
  g.vertices.resize(g.num_vertices);
  for (int i = 0; i < g.num_vertices; ++i) g.vertices[i] = {cage.V(i, 0), cage.V(i, 1), cage.V(i, 2)};
  g.faces.resize(g.num_faces);
  std::vector<std::array<int, 3>> keyed;  // (a, b, slot) with a < b, slot = 3 f + k
  keyed.reserve(3 * g.num_faces);
  for (int f = 0; f < g.num_faces; ++f) {
    for (int k = 0; k < 3; ++k) g.faces[f][k] = cage.F(f, k);
    for (int k = 0; k < 3; ++k) {
      const int a = g.faces[f][k], b = g.faces[f][(k + 1) % 3];
      keyed.push_back({std::min(a, b), std::max(a, b), 3 * f + k});
    }
  }
  std::sort(keyed.begin(), keyed.end());
  g.face_edge.resize(g.num_faces);
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i][0] != keyed[i - 1][0] || keyed[i][1] != keyed[i - 1][1]) {
      g.edges.push_back({keyed[i][0], keyed[i][1]});
    }
    const int e = static_cast<int>(g.edges.size()) - 1;
    const int f = keyed[i][2] / 3, k = keyed[i][2] % 3;
    const bool forward = g.faces[f][k] == keyed[i][0];
    g.face_edge[f][k] = 2 * e + (forward ? 0 : 1);
  }
  g.normals.resize(g.num_faces);
  g.double_area.resize(g.num_faces);
  g.edge_normals.resize(g.num_faces);
  g.edge_length.resize(g.num_faces);
  for (int f = 0; f < g.num_faces; ++f) {
    const Vec3 p0 = g.vertices[g.faces[f][0]], p1 = g.vertices[g.faces[f][1]],
               p2 = g.vertices[g.faces[f][2]];
    const Vec3 n = cross(p1 - p0, p2 - p0);
    const double len = std::sqrt(dot(n, n));
    g.double_area[f] = len;
    g.normals[f] = (1.0 / len) * n;
    for (int k = 0; k < 3; ++k) {
      const Vec3 t = g.vertices[g.faces[f][(k + 1) % 3]] - g.vertices[g.faces[f][k]];
      const double l = std::sqrt(dot(t, t));
      g.edge_length[f][k] = l;
      g.edge_normals[f][k] = (1.0 / l) * cross(t, g.normals[f]);  // outward in the face plane
    }
  }
  g.diagonal = bounding_box_diagonal(cage.V);
  g.surface_tol = kSurfaceRelTol * g.diagonal;
  return g;
}

bool on_face(const CageGeometry& g, int f, const Vec3& x, std::array<double, 3>& beta) {
  const auto& face = g.faces[f];
  const Vec3 a0 = g.vertices[face[0]] - x;
  if (std::abs(dot(g.normals[f], a0)) > g.surface_tol) return false;
  // d_k: signed distance of the projection of x to edge line k (positive inside).
  double d[3];
  for (int k = 0; k < 3; ++k) {
    d[k] = dot(g.edge_normals[f][k], g.vertices[face[k]] - x);
    if (d[k] < -g.surface_tol) return false;
  }
  // Barycentric of corner k+2 is the area of the sub-triangle on edge k.
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    const double b = std::max(d[k], 0.0) * g.edge_length[f][k];
    beta[(k + 2) % 3] = b;
    sum += b;
  }
  for (int k = 0; k < 3; ++k) beta[k] /= sum;
  return true;
}

}  // namespace coords_internal
}  // namespace cagex
