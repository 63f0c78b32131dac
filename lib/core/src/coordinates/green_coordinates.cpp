// Green coordinates: Lipman, Levin, Cohen-Or 2008, "Green Coordinates", for
// points inside (and on) a closed triangle cage. With G(y, x) = -1/(4 pi |y - x|):
//   phi_i(x) = integral over the faces around v_i of hat_i(y) dG/dn_y dA,
//   psi_j(x) = -integral over face j of G dA,
// so that x = sum_i phi_i v_i + sum_j psi_j n_j (Green's third identity).
// Instead of Lipman's GCTriInt (Appendix, six 1-D integrals per face) the two
// face integrals are evaluated in closed form from the same three quantities
// per face, which is algebraically the same and about 5x cheaper:
//   Omega = signed solid angle of the face (Van Oosterom and Strackee 1983),
//   L_e   = integral over edge e of 1/|y - x| ds (one log, shared by the two
//           faces of the edge),
//   h     = n . (v_0 - x), d_e = nu_e . (v_e - x) (nu_e the in-plane outward
//           normal of edge e).
// In-plane Gauss theorem gives
//   integral_T 1/r dA = sum_e d_e L_e - h Omega,
//   integral_T (y - x) h / r^3 dA = h (Omega n - sum_e nu_e L_e) =: h q,
// and since the hat functions are the barycentric coordinates, the second is
// sum_k phi_k (v_k - x); Cramer's rule with det(v_0 - x, v_1 - x, v_2 - x) = 2 A h
// gives phi_k = q . ((v_{k+1} - x) x (v_{k+2} - x)) / (8 pi A) without dividing by h.
// The logs use the cancellation-free form r + s = rho^2 / (r - s) for s < 0.
//
// Points on the surface (within 1e-12 of the cage diagonal of a face): the faces
// they lie on have h = 0, where the L_e terms vanish from phi (nu_e is orthogonal
// to every c_k) and phi_k = Omega_f beta_k / (4 pi) with beta the barycentrics.
// Omega_f depends on the approach direction at an edge or vertex, but only the
// sum over the faces containing x matters there (they share beta), and that sum
// is 4 pi minus the other faces' solid angles (the winding number is one).
#include <algorithm>
#include <cmath>

#include "cage_geometry.h"

namespace cagex::coords_internal {

double green_point(const CageGeometry& g, const Vec3& x, Scratch& s, double* phi_row,
                   double* psi_row, long stride) {
  const int nv = g.num_vertices, nf = g.num_faces, ne = static_cast<int>(g.edges.size());
  Vec3* a = s.a.data();
  double* r = s.r.data();
  for (int i = 0; i < nv; ++i) {
    a[i] = g.vertices[i] - x;
    r[i] = std::sqrt(dot(a[i], a[i]));
    s.w[i] = 0;
  }
  // Per edge a->b: c = a_a x a_b and L = integral of 1/r along the edge.
  Vec3* c = s.c.data();
  double* L = s.edge_value.data();
  for (int e = 0; e < ne; ++e) {
    const int ia = g.edges[e][0], ib = g.edges[e][1];
    const Vec3 ce = cross(a[ia], a[ib]);
    c[e] = ce;
    const Vec3 t = a[ib] - a[ia];
    const double tt = dot(t, t);
    const double len = std::sqrt(tt);
    // s_a, s_b: positions of the end points along the edge relative to the foot
    // of x; rho2: squared distance of x to the edge line (= |c|^2 / |t|^2).
    const double sa = dot(a[ia], t) / len, sb = dot(a[ib], t) / len;
    const double rho2 = dot(ce, ce) / tt;
    const double pa = sa >= 0 ? r[ia] + sa : rho2 / (r[ia] - sa);
    const double pb = sb >= 0 ? r[ib] + sb : rho2 / (r[ib] - sb);
    L[e] = (pa > 0 && pb > 0) ? std::log(pb / pa) : 0.0;  // 0: x on the edge (unused then)
  }
  s.touching.clear();
  s.beta.clear();
  double regular_solid_angle = 0;
  constexpr double inv4pi = 0.25 / M_PI;
  for (int f = 0; f < nf; ++f) {
    const auto& face = g.faces[f];
    const auto& fe = g.face_edge[f];
    const Vec3& n = g.normals[f];
    const Vec3& a0 = a[face[0]];
    const Vec3& a1 = a[face[1]];
    const Vec3& a2 = a[face[2]];
    const double h = dot(n, a0);
    Vec3 ck[3];
    for (int k = 0; k < 3; ++k) {
      const int e = fe[k] >> 1;
      ck[k] = (fe[k] & 1) ? -1.0 * c[e] : c[e];
    }
    double d[3], Le[3];
    double S = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = dot(g.edge_normals[f][k], a[face[k]]);
      Le[k] = L[fe[k] >> 1];
    }
    std::array<double, 3> beta;
    if (std::abs(h) <= g.surface_tol && on_face(g, f, x, beta)) {
      // psi: h = 0 and d_e L_e -> 0 on the edges through x.
      for (int k = 0; k < 3; ++k) {
        if (d[k] > g.surface_tol) S += d[k] * Le[k];
      }
      psi_row[f * stride] = S * inv4pi;
      s.touching.push_back(f);
      s.beta.push_back(beta);
      continue;
    }
    const double D = dot(a0, ck[1]);
    const double omega =
        2.0 * atan2_one_division(D, r[face[0]] * r[face[1]] * r[face[2]] + dot(a0, a1) * r[face[2]] +
                                dot(a0, a2) * r[face[1]] + dot(a1, a2) * r[face[0]]);
    regular_solid_angle += omega;
    for (int k = 0; k < 3; ++k) S += d[k] * Le[k];
    S -= h * omega;
    psi_row[f * stride] = S * inv4pi;
    const Vec3 q = omega * n - (Le[0] * g.edge_normals[f][0] + Le[1] * g.edge_normals[f][1] +
                                Le[2] * g.edge_normals[f][2]);
    const double scale = inv4pi / g.double_area[f];
    s.w[face[0]] += dot(q, ck[1]) * scale;
    s.w[face[1]] += dot(q, ck[2]) * scale;
    s.w[face[2]] += dot(q, ck[0]) * scale;
  }
  double winding = regular_solid_angle * inv4pi;
  if (!s.touching.empty()) {
    const double share = (4.0 * M_PI - regular_solid_angle) / static_cast<double>(s.touching.size());
    for (std::size_t t = 0; t < s.touching.size(); ++t) {
      const auto& face = g.faces[s.touching[t]];
      for (int k = 0; k < 3; ++k) s.w[face[k]] += share * inv4pi * s.beta[t][k];
    }
    winding = 1.0;
  }
  for (int i = 0; i < nv; ++i) phi_row[i * stride] = s.w[i];
  return winding;
}

}  // namespace cagex::coords_internal
