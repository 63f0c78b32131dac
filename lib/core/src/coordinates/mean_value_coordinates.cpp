// Mean value coordinates for closed triangle cages: Ju, Schaefer, Warren 2005,
// "Mean Value Coordinates for Closed Triangular Meshes", in the vector form of
// Floater, Kos, Reimers 2005 (Sec. 3). For each face the mean vector of its
// spherical triangle, m = 1/2 sum_edges theta_e n_e (theta_e the arc length,
// n_e the unit normal of the plane through x and the edge), is written as
// m = sum_k lambda_k u_k in the unit vectors u_k towards the corners, and
// w_k += lambda_k / d_k. Cramer's rule gives lambda_k = (m . (u_{k+1} x u_{k+2})) / D
// with the common denominator D = det(u_0, u_1, u_2). Near a face D -> 0 for
// that face's three weights alike, so the normalised coordinates stay exact to
// rounding (unlike the 1 - c^2 form of Ju et al.'s pseudo-code, which loses all
// digits within 1e-8 of a face). Points on a face (within 1e-12 of the cage
// diagonal) get that face's barycentric coordinates, points on a vertex the
// delta; a face whose plane (but not the face) contains x contributes nothing
// (Ju et al. 2005, Fig. 4). Arc lengths by atan2(|u_a x u_b|, u_a . u_b), which
// is accurate for all angles (Cephes atan, see half_angle_over_sine).
#include <cmath>

#include "cage_geometry.h"

namespace cagex::coords_internal {

double mean_value_point(const CageGeometry& g, const Vec3& x, Scratch& s, double* phi_row,
                        long stride) {
  const int nv = g.num_vertices, nf = g.num_faces, ne = static_cast<int>(g.edges.size());
  // On the surface: barycentric coordinates of the face (delta on a vertex).
  for (int f = 0; f < nf; ++f) {
    const double h = dot(g.normals[f], g.vertices[g.faces[f][0]] - x);
    if (std::abs(h) <= g.surface_tol) {
      std::array<double, 3> beta;
      if (on_face(g, f, x, beta)) {
        for (int i = 0; i < nv; ++i) phi_row[i * stride] = 0;
        for (int k = 0; k < 3; ++k) phi_row[g.faces[f][k] * stride] += beta[k];
        return 1.0;
      }
    }
  }
  Vec3* u = s.a.data();
  double* d = s.r.data();  // inverse distances
  for (int i = 0; i < nv; ++i) {
    const Vec3 a = g.vertices[i] - x;
    const double len = std::sqrt(dot(a, a));
    const double inv = 1.0 / len;
    d[i] = inv;  // 1 / |v_i - x|
    u[i] = inv * a;
    s.w[i] = 0;
  }
  // Per edge: c = u_a x u_b and theta / (2 |c|), so that theta/2 n_e = c * that.
  Vec3* c = s.c.data();
  double* half_theta_over_sin = s.edge_value.data();
  for (int e = 0; e < ne; ++e) {
    const Vec3& ua = u[g.edges[e][0]];
    const Vec3& ub = u[g.edges[e][1]];
    const Vec3 ce = cross(ua, ub);
    const double sn = std::sqrt(dot(ce, ce));
    c[e] = ce;
    half_theta_over_sin[e] = sn > 0 ? half_angle_over_sine(sn, dot(ua, ub)) : 0.0;
  }
  int crossings = 0;  // exits minus entries of the ray x + t e_x
  for (int f = 0; f < nf; ++f) {
    const auto& fe = g.face_edge[f];
    const auto& face = g.faces[f];
    // c_k = u_k x u_{k+1} for the face's own edge direction.
    Vec3 ck[3];
    Vec3 m{0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const int e = fe[k] >> 1;
      const double sign = (fe[k] & 1) ? -1.0 : 1.0;
      ck[k] = sign * c[e];
      m = m + half_theta_over_sin[e] * ck[k];
    }
    const Vec3& u0 = u[face[0]];
    const double D = dot(u0, ck[1]);
    // Winding number by the signed crossings of the ray x + t e_x, t > 0: the
    // ray passes through the face when the three yz-orientations (c_k).x have
    // one sign. Each edge's sign comes from its stored (canonical) direction,
    // with 0 counted as positive, so the two faces of an edge never both claim
    // (nor both miss) a ray through it: the count is an exact integer.
    {
      bool pos[3];
      for (int k = 0; k < 3; ++k) {
        const bool canonical_pos = c[fe[k] >> 1].x >= 0;
        pos[k] = (fe[k] & 1) ? !canonical_pos : canonical_pos;
      }
      const double nx = g.normals[f].x;
      if (pos[0] == pos[1] && pos[1] == pos[2] && D * nx > 0) crossings += nx > 0 ? 1 : -1;
    }
    if (D == 0) continue;  // x in the plane of the face, outside it: no contribution
    if (std::abs(dot(g.normals[f], g.vertices[face[0]] - x)) <= g.surface_tol) continue;
    const double inv = 1.0 / D;
    s.w[face[0]] += dot(m, ck[1]) * inv * d[face[0]];
    s.w[face[1]] += dot(m, ck[2]) * inv * d[face[1]];
    s.w[face[2]] += dot(m, ck[0]) * inv * d[face[2]];
  }
  double sum = 0;
  for (int i = 0; i < nv; ++i) sum += s.w[i];
  const double inv_sum = 1.0 / sum;
  for (int i = 0; i < nv; ++i) phi_row[i * stride] = s.w[i] * inv_sum;
  return crossings;
}

}  // namespace cagex::coords_internal
