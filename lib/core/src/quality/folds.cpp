// Inverted faces: folds against the rotated neighbourhood and closed
// components turned inside out (see folds.h).
#include "cagex/quality/folds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>

#include "cagex/mesh/error.h"
#include "cagex/mesh/rotation.h"

namespace cagex {

Eigen::Vector3d face_vector_area(const Eigen::MatrixX3d& V, FaceRef face) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (int k = 0; k < face.size; ++k) {
    const Eigen::Vector3d p = V.row(face[k]), q = V.row(face[(k + 1) % face.size]);
    a += p.cross(q);
  }
  return 0.5 * a;
}

namespace {

// Neighbouring polygons with more corners than this contribute only the
// corners beside the shared vertex to a face's neighbourhood.
constexpr int kLargeFace = 64;

// Faces whose normal at V1 points against the rest normal turned by the best
// rotation of their neighbourhood (Kabsch, det = +1). Faces in parallel; each
// task marks the neighbourhood's vertices in its own stamp array instead of
// sorting them.
std::vector<char> folded(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V1) {
  const int n = mesh.num_vertices(), nf = mesh.num_faces();
  // Faces around each vertex, CSR.
  // around_corner: the vertex's position in that face.
  std::vector<int> start(n + 1, 0), around(mesh.face_vertices().size()),
      around_corner(mesh.face_vertices().size());
  for (int v : mesh.face_vertices()) ++start[v + 1];
  for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int f = 0; f < nf; ++f) {
      const FaceRef face = mesh.face(f);
      for (int c = 0; c < face.size; ++c) {
        around_corner[fill[face[c]]] = c;
        around[fill[face[c]]++] = f;
      }
    }
  }
  const double d0 = bounding_box_diagonal(mesh.V), d1 = bounding_box_diagonal(V1);
  const double tiny0 = 1e-14 * d0 * d0, tiny1 = 1e-14 * d1 * d1;

  std::vector<char> out(nf, 0);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, nf, 1024), [&](const tbb::blocked_range<int>& range) {
        std::vector<int> stamp(n, -1);
        for (int f = range.begin(); f < range.end(); ++f) {
          const FaceRef face = mesh.face(f);
          const Eigen::Vector3d n0 = face_vector_area(mesh.V, face),
                                n1 = face_vector_area(V1, face);
          if (!(n0.norm() > tiny0) || !(n1.norm() > tiny1)) continue;  // degenerate: no orientation
          // Moments of the neighbourhood about the face's first vertex (at rest and
          // deformed), in one pass: H = sum p q^T - m c0 c1^T.
          const Eigen::RowVector3d o0 = mesh.V.row(face[0]), o1 = V1.row(face[0]);
          Eigen::Vector3d s0 = Eigen::Vector3d::Zero(), s1 = Eigen::Vector3d::Zero();
          Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
          int m = 0;
          auto add = [&](int u) {
            if (stamp[u] == f) return;
            stamp[u] = f;
            const Eigen::Vector3d p = (mesh.V.row(u) - o0).transpose(),
                                  q = (V1.row(u) - o1).transpose();
            s0 += p;
            s1 += q;
            H += p * q.transpose();
            ++m;
          };
          for (int v : face)
            for (int k = start[v]; k < start[v + 1]; ++k) {
              const FaceRef g = mesh.face(around[k]);
              if (g.size <= kLargeFace) {
                for (int u : g) add(u);
              } else {
                // A huge polygon (a cylinder's 20000-gon cap) adds only the
                // corners beside v: else every face touching it would visit
                // all of its corners, quadratic in its size.
                const int c = around_corner[k];
                add(g[(c + g.size - 1) % g.size]);
                add(g[c]);
                add(g[(c + 1) % g.size]);
              }
            }
          H -= s0 * s1.transpose() / m;
          // The rotation nearest to H^T (Kabsch): it turns the p's onto the q's.
          const Eigen::Matrix3d R = nearest_rotation(H.transpose());
          out[f] = (R * n0).dot(n1) < 0.0;
        }
      });
  return out;
}

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Faces of closed components (vertex-connected) whose signed volume has
// opposite signs at mesh.V and at V1.
std::vector<char> inside_out(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V1) {
  const int n = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.face(f)) parent[find_root(parent, v)] = find_root(parent, mesh.face(f)[0]);
  // A component is closed when every edge is used as often in one direction
  // as in the other: then its signed volume does not depend on the origin.
  std::vector<std::pair<std::uint64_t, int>> edges;
  edges.reserve(mesh.num_corners());
  for (int f = 0; f < nf; ++f) {
    const FaceRef r = mesh.face(f);
    for (int k = 0; k < r.size; ++k) {
      const int a = r[k], b = r[(k + 1) % r.size];
      const std::uint64_t key =
          (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
      edges.emplace_back(key, a < b ? 1 : -1);
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<bool> open(n, false);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    int balance = 0;
    for (; j < edges.size() && edges[j].first == edges[i].first; ++j) balance += edges[j].second;
    if (balance != 0) open[find_root(parent, static_cast<int>(edges[i].first >> 32))] = true;
    i = j;
  }
  // Signed volume per component: sum over faces of (p_0 - c) . A_f / 3, the
  // volume of the fan triangulation against the centroid c.
  const Eigen::RowVector3d c0 = mesh.V.colwise().mean(), c1 = V1.colwise().mean();
  std::vector<double> vol0(n, 0.0), vol1(n, 0.0);
  for (int f = 0; f < nf; ++f) {
    const FaceRef r = mesh.face(f);
    const int root = find_root(parent, r[0]);
    vol0[root] += (mesh.V.row(r[0]) - c0).dot(face_vector_area(mesh.V, r).transpose()) / 3.0;
    vol1[root] += (V1.row(r[0]) - c1).dot(face_vector_area(V1, r).transpose()) / 3.0;
  }
  const double d0 = bounding_box_diagonal(mesh.V), d1 = bounding_box_diagonal(V1);
  const double tiny0 = 1e-9 * d0 * d0 * d0, tiny1 = 1e-9 * d1 * d1 * d1;
  std::vector<char> out(nf, 0);
  for (int f = 0; f < nf; ++f) {
    const int root = find_root(parent, mesh.face(f)[0]);
    out[f] = !open[root] && std::abs(vol0[root]) > tiny0 && std::abs(vol1[root]) > tiny1 &&
             (vol0[root] > 0.0) != (vol1[root] > 0.0);
  }
  return out;
}

}  // namespace

std::vector<int> inverted_faces(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V1) {
  if (V1.rows() != mesh.V.rows())
    throw Error(ErrorKind::Mismatch, "inverted_faces: " + std::to_string(V1.rows()) +
                                         " positions for a mesh of " +
                                         std::to_string(mesh.V.rows()) + " vertices");
  const std::vector<char> fold = folded(mesh, V1), turned = inside_out(mesh, V1);
  std::vector<int> out;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (fold[f] || turned[f]) out.push_back(f);
  return out;
}

std::vector<char> inverted_among(const SurfaceMesh& mesh, const std::vector<int>& faces,
                                 const Eigen::MatrixX3d& V1,
                                 const std::vector<std::vector<int>>* vertex_faces) {
  std::vector<char> verdict(faces.size(), 0);
  if (faces.empty()) return verdict;
  const int nv = mesh.num_vertices();
  std::vector<char> corner(static_cast<std::size_t>(nv), 0);
  for (int f : faces)
    for (int v : mesh.face(f)) corner[static_cast<std::size_t>(v)] = 1;
  std::vector<int> near;  // the faces sharing a corner with one of `faces`, sorted
  if (vertex_faces) {
    for (int f : faces)
      for (int v : mesh.face(f))
        if (corner[static_cast<std::size_t>(v)] == 1) {
          corner[static_cast<std::size_t>(v)] = 2;  // listed
          near.insert(near.end(), (*vertex_faces)[static_cast<std::size_t>(v)].begin(),
                      (*vertex_faces)[static_cast<std::size_t>(v)].end());
        }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
  } else {
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int v : mesh.face(f))
        if (corner[static_cast<std::size_t>(v)]) {
          near.push_back(f);
          break;
        }
  }
  std::vector<int> local(static_cast<std::size_t>(nv), -1), global;
  SurfaceMesh piece;
  std::vector<int> corners;
  for (int f : near) {
    corners.clear();
    for (int v : mesh.face(f)) {
      if (local[static_cast<std::size_t>(v)] < 0)
        local[static_cast<std::size_t>(v)] = static_cast<int>(global.size()), global.push_back(v);
      corners.push_back(local[static_cast<std::size_t>(v)]);
    }
    piece.add_face(corners);
  }
  piece.V.resize(static_cast<Eigen::Index>(global.size()), 3);
  Eigen::MatrixX3d B(piece.V.rows(), 3);
  for (std::size_t k = 0; k < global.size(); ++k) {
    piece.V.row(static_cast<Eigen::Index>(k)) = mesh.V.row(global[k]);
    B.row(static_cast<Eigen::Index>(k)) = V1.row(global[k]);
  }
  const std::vector<char> fold = folded(piece, B);
  for (std::size_t i = 0, j = 0; i < faces.size(); ++i) {
    while (near[j] < faces[i]) ++j;
    verdict[i] = fold[j];
  }
  return verdict;
}

}  // namespace cagex
