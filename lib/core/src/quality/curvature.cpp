// Meyer, Desbrun, Schroeder, Barr 2003: cotangent mean-curvature normal
// (Eq. 8), angle-deficit Gaussian curvature (Eq. 9) and the mixed Voronoi
// area (Fig. 4) that both divide by.
#include "cagex/quality/curvature.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace cagex {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

VertexCurvature vertex_curvature(const SurfaceMesh& mesh) {
  const int n = mesh.num_vertices();
  const Eigen::MatrixX3i T = triangulate(mesh);
  const Eigen::MatrixX3d& V = mesh.V;

  Eigen::MatrixX3d mean_normal = Eigen::MatrixX3d::Zero(n, 3);  // sum (cot a + cot b)(x_i - x_j)
  Eigen::MatrixX3d area_normal = Eigen::MatrixX3d::Zero(n, 3);  // area-weighted normals
  Eigen::VectorXd angle_sum = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd area = Eigen::VectorXd::Zero(n);
  std::vector<int> faces_at(n, 0);
  std::unordered_map<std::uint64_t, int> edge_count;
  edge_count.reserve(static_cast<std::size_t>(3 * T.rows()));

  const double diag = bounding_box_diagonal(V);
  const double tiny_area = 1e-14 * diag * diag;

  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const int idx[3] = {T(t, 0), T(t, 1), T(t, 2)};
    for (int k = 0; k < 3; ++k) {
      ++edge_count[edge_key(idx[k], idx[(k + 1) % 3])];
      ++faces_at[idx[k]];
    }
    const Eigen::Vector3d p[3] = {V.row(idx[0]), V.row(idx[1]), V.row(idx[2])};
    const Eigen::Vector3d cross = (p[1] - p[0]).cross(p[2] - p[0]);
    const double tri_area = 0.5 * cross.norm();
    if (!(tri_area > tiny_area)) continue;  // degenerate: contributes nothing
    double angle[3], cot[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k];
      const Eigen::Vector3d b = p[(k + 2) % 3] - p[k];
      const double c = a.dot(b), s = a.cross(b).norm();
      angle[k] = std::atan2(s, c);
      cot[k] = c / s;
    }
    for (int k = 0; k < 3; ++k) {
      const int i = idx[(k + 1) % 3], j = idx[(k + 2) % 3];
      const Eigen::Vector3d d = p[(k + 1) % 3] - p[(k + 2) % 3];  // x_i - x_j
      mean_normal.row(i) += cot[k] * d.transpose();
      mean_normal.row(j) -= cot[k] * d.transpose();
      angle_sum[idx[k]] += angle[k];
      area_normal.row(idx[k]) += cross.transpose();
    }
    // Mixed area (Meyer et al. Fig. 4): Voronoi for non-obtuse triangles,
    // else half the area to the obtuse corner and a quarter to the others.
    const int obtuse = angle[0] > kPi / 2 ? 0 : angle[1] > kPi / 2 ? 1 : angle[2] > kPi / 2 ? 2 : -1;
    for (int k = 0; k < 3; ++k) {
      if (obtuse < 0) {
        const int q = (k + 1) % 3, r = (k + 2) % 3;
        area[idx[k]] += ((p[r] - p[k]).squaredNorm() * cot[q] + (p[q] - p[k]).squaredNorm() * cot[r]) / 8.0;
      } else {
        area[idx[k]] += obtuse == k ? tri_area / 2.0 : tri_area / 4.0;
      }
    }
  }

  VertexCurvature out;
  out.mean = Eigen::VectorXd::Zero(n);
  out.gaussian = Eigen::VectorXd::Zero(n);
  out.area = area;
  out.boundary.assign(n, false);
  for (int v = 0; v < n; ++v) out.boundary[v] = faces_at[v] == 0;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = T(t, k), b = T(t, (k + 1) % 3);
      if (edge_count[edge_key(a, b)] == 1) out.boundary[a] = out.boundary[b] = true;
    }

  for (int v = 0; v < n; ++v) {
    if (out.boundary[v] || !(area[v] > 0.0)) continue;
    const Eigen::Vector3d k = mean_normal.row(v).transpose() / (2.0 * area[v]);  // = 2 H n
    const double sign = k.dot(area_normal.row(v).transpose()) >= 0.0 ? 1.0 : -1.0;
    out.mean[v] = sign * 0.5 * k.norm();
    out.gaussian[v] = (2.0 * kPi - angle_sum[v]) / area[v];
  }
  return out;
}

}  // namespace cagex
