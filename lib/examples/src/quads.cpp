// Quad-dominant remeshing by greedy triangle pairing, and cutting an opening.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "cagex/mesh/error.h"
#include "cagex/examples.h"
#include "internal.h"

namespace cagex::examples {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;
constexpr double kMaxFoldDeg = 50.0;

double corner_angle(const Eigen::Vector3d& prev, const Eigen::Vector3d& at, const Eigen::Vector3d& next) {
  const Eigen::Vector3d u = prev - at, v = next - at;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

Eigen::Vector3d triangle_normal(const Eigen::MatrixX3d& V, int a, int b, int c) {
  return (V.row(b) - V.row(a)).cross(V.row(c) - V.row(a)).transpose();
}

}  // namespace

SurfaceMesh pair_triangles_into_quads(const SurfaceMesh& tri, double max_score_deg) {
  if (!tri.is_triangle_mesh())
    throw Error(ErrorKind::InvalidArgument, "pair_triangles_into_quads: input has non-triangle faces");
  const Eigen::MatrixX3i F = tri.triangles();
  const Eigen::MatrixX3d& V = tri.V;
  // Directed edge (a, b) -> face and the corner opposite it.
  std::map<std::pair<int, int>, std::pair<int, int>> directed;
  for (int f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) directed[{F(f, c), F(f, (c + 1) % 3)}] = {f, F(f, (c + 2) % 3)};

  struct Candidate {
    double score;
    int f1, f2;
    int quad[4];
  };
  std::vector<Candidate> candidates;
  for (const auto& [edge, face_opposite] : directed) {
    const int u = edge.first, v = edge.second;
    if (u > v) continue;  // each interior edge once
    const auto twin = directed.find({v, u});
    if (twin == directed.end()) continue;  // boundary edge
    const int f1 = face_opposite.first, w1 = face_opposite.second;
    const int f2 = twin->second.first, w2 = twin->second.second;
    // f1 = (u, v, w1), f2 = (v, u, w2): the union is the quad (v, w1, u, w2).
    const int q[4] = {v, w1, u, w2};
    const Eigen::Vector3d n = triangle_normal(V, u, v, w1).normalized() + triangle_normal(V, v, u, w2).normalized();
    // Convex only: both triangles of the other diagonal face the same way.
    if (triangle_normal(V, v, w1, w2).dot(n) <= 0 || triangle_normal(V, w1, u, w2).dot(n) <= 0) continue;
    double score = 0;
    for (int c = 0; c < 4; ++c) {
      const double angle = corner_angle(V.row(q[(c + 3) % 4]).transpose(), V.row(q[c]).transpose(),
                                        V.row(q[(c + 1) % 4]).transpose());
      score = std::max(score, std::abs(angle - 90.0 * kDegree));
    }
    const Eigen::Vector3d n1 = triangle_normal(V, u, v, w1).normalized();
    const Eigen::Vector3d n2 = triangle_normal(V, v, u, w2).normalized();
    // Too strongly folded across the shared edge: not a sensible quad.
    if (std::acos(std::clamp(n1.dot(n2), -1.0, 1.0)) > kMaxFoldDeg * kDegree) continue;
    candidates.push_back({score, f1, f2, {q[0], q[1], q[2], q[3]}});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score < b.score; });

  // Greedy matching, best quads first ...
  const int nf = static_cast<int>(F.rows());
  std::vector<int> match(nf, -1);  // candidate index chosen for each face
  std::vector<std::vector<int>> options(nf);
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    const Candidate& c = candidates[i];
    if (c.score > max_score_deg * kDegree) break;
    options[c.f1].push_back(i);
    options[c.f2].push_back(i);
    if (match[c.f1] >= 0 || match[c.f2] >= 0) continue;
    match[c.f1] = match[c.f2] = i;
  }
  // ... then augmenting paths (unmatched - matched - ... - unmatched, at most
  // 2 * kDepth + 1 pairs long), each raising the quad count by one. Visited
  // faces are marked, so every path found is simple and valid.
  constexpr int kDepth = 4;
  const auto other = [&](int i, int f) { return candidates[i].f1 == f ? candidates[i].f2 : candidates[i].f1; };
  std::vector<int> visited(nf, -1);
  std::vector<int> path;  // candidate indices along the path, alternating unmatched/matched
  std::function<bool(int, int, int)> augment = [&](int f, int depth, int stamp) -> bool {
    visited[f] = stamp;
    for (int i : options[f]) {
      const int g = other(i, f);
      if (visited[g] == stamp) continue;
      if (match[g] < 0) {
        path.push_back(i);
        return true;
      }
      if (depth == 0) continue;
      const int h = other(match[g], g);
      if (visited[h] == stamp) continue;
      visited[g] = stamp;
      path.push_back(i);
      path.push_back(match[g]);
      if (augment(h, depth - 1, stamp)) return true;
      path.pop_back();
      path.pop_back();
    }
    return false;
  };
  for (int f = 0; f < nf; ++f) {
    if (match[f] >= 0 || options[f].empty()) continue;
    path.clear();
    if (!augment(f, kDepth, f)) continue;
    for (std::size_t k = 0; k < path.size(); k += 2) {  // flip: take the unmatched pairs
      const Candidate& c = candidates[path[k]];
      match[c.f1] = match[c.f2] = path[k];
    }
  }
  SurfaceMesh out;
  out.V = V;
  for (int f = 0; f < nf; ++f) {
    if (match[f] < 0) {
      out.add_face({F(f, 0), F(f, 1), F(f, 2)});
    } else if (std::min(candidates[match[f]].f1, candidates[match[f]].f2) == f) {
      const int* q = candidates[match[f]].quad;
      out.add_face({q[0], q[1], q[2], q[3]});
    }
  }
  return out;
}

SurfaceMesh cut_opening(const SurfaceMesh& mesh, const Eigen::Vector3d& centre, double radius,
                        std::vector<int>* kept_vertices) {
  std::vector<bool> keep_face(mesh.num_faces(), true);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v : mesh.face(f)) c += mesh.V.row(v).transpose();
    c /= mesh.face_size(f);
    if ((c - centre).norm() < radius) keep_face[f] = false;
  }
  std::vector<int> remap(mesh.num_vertices(), -1);
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (keep_face[f])
      for (int v : mesh.face(f)) remap[v] = 0;
  std::vector<int> kept;
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if (remap[i] == 0) {
      remap[i] = static_cast<int>(kept.size());
      kept.push_back(i);
    }
  SurfaceMesh out;
  out.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(kept[i]);
  std::vector<int> face;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (!keep_face[f]) continue;
    face.clear();
    for (int v : mesh.face(f)) face.push_back(remap[v]);
    out.add_face(face);
  }
  if (kept_vertices) *kept_vertices = std::move(kept);
  return out;
}

}  // namespace cagex::examples
