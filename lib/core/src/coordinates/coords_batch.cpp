// Batched (SIMD) mean value and Green coordinate kernels: the same
// mathematics as mean_value_coordinates.cpp (Ju et al. 2005 in the vector form
// of Floater et al. 2005) and green_coordinates.cpp (Lipman et al. 2008 in
// closed form), for kBatch points at once. See coords_batch.h.
//
// Each kernel body is an always-inline function of plain loops over the
// lanes; thin wrappers compile it for the generic target, for AVX2
// (x86-64-v3) and for AVX-512 (x86-64-v4), and the caller picks one with
// best_batch_isa() (__builtin_cpu_supports). Selects instead of branches in
// the lane loops; points needing the exact boundary treatment are flagged and
// left to the scalar kernels.
#include "coords_batch.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fast_math.h"

namespace cagex::coords_internal {

namespace {

constexpr int W = kBatch;

// Lanes whose flag is nonzero, as a bit mask.
CAGEX_ALWAYS_INLINE unsigned lane_mask(const double* flag) {
  unsigned mask = 0;
  for (int l = 0; l < W; ++l) mask |= (flag[l] != 0 ? 1u : 0u) << l;
  return mask;
}

// Flags the lanes within 2 surface_tol of some face plane (the scalar kernels
// test surface_tol: the factor 2 leaves every borderline point to them).
CAGEX_ALWAYS_INLINE void flag_near_face_planes(const CageGeometry& g, const double (&xs)[W],
                                               const double (&ys)[W], const double (&zs)[W],
                                               double (&flag)[W]) {
  const double tol = 2.0 * g.surface_tol;
  for (int f = 0; f < g.num_faces; ++f) {
    const double nx = g.normals[f].x, ny = g.normals[f].y, nz = g.normals[f].z;
    const Vec3& v0 = g.vertices[g.faces[f][0]];
    const double vx = v0.x, vy = v0.y, vz = v0.z;
    for (int l = 0; l < W; ++l) {
      const double h = nx * (vx - xs[l]) + ny * (vy - ys[l]) + nz * (vz - zs[l]);
      flag[l] = std::abs(h) <= tol ? 1.0 : flag[l];
    }
  }
}

// The lanes' coordinates as local arrays (no aliasing with the scratch).
#define CAGEX_LOAD_LANES(X)                              \
  double xs[W], ys[W], zs[W];                            \
  for (int l = 0; l < W; ++l) xs[l] = (X)[l];            \
  for (int l = 0; l < W; ++l) ys[l] = (X)[W + l];        \
  for (int l = 0; l < W; ++l) zs[l] = (X)[2 * W + l]

// Vertex stage of mean value coordinates: unit vectors u_i towards the
// vertices and inverse distances 1/|v_i - x|; clears the weights.
CAGEX_ALWAYS_INLINE void mvc_vertices(const Vec3* __restrict V, int nv, const double* __restrict xs,
                                      const double* __restrict ys, const double* __restrict zs,
                                      double* __restrict ux, double* __restrict uy,
                                      double* __restrict uz, double* __restrict inv_d,
                                      double* __restrict w) {
  for (int i = 0; i < nv; ++i) {
    const double vx = V[i].x, vy = V[i].y, vz = V[i].z;
    for (int l = 0; l < W; ++l) {
      const double ax = vx - xs[l], ay = vy - ys[l], az = vz - zs[l];
      const double inv = 1.0 / std::sqrt(ax * ax + ay * ay + az * az);
      inv_d[i * W + l] = inv;
      ux[i * W + l] = inv * ax;
      uy[i * W + l] = inv * ay;
      uz[i * W + l] = inv * az;
      w[i * W + l] = 0;
    }
  }
}

// Edge stage: c = u_a x u_b and theta / (2 |c|) per edge a->b.
CAGEX_ALWAYS_INLINE void mvc_edges(const std::array<int, 2>* __restrict E, int ne,
                                   const double* __restrict ux, const double* __restrict uy,
                                   const double* __restrict uz, double* __restrict cx,
                                   double* __restrict cy, double* __restrict cz,
                                   double* __restrict hts) {
  for (int e = 0; e < ne; ++e) {
    const int a = E[e][0] * W, b = E[e][1] * W;
    for (int l = 0; l < W; ++l) {
      const double ax = ux[a + l], ay = uy[a + l], az = uz[a + l];
      const double bx = ux[b + l], by = uy[b + l], bz = uz[b + l];
      const double x = ay * bz - az * by, y = az * bx - ax * bz, z = ax * by - ay * bx;
      const double sn = std::sqrt(x * x + y * y + z * z);
      const double value = half_angle_over_sine(sn, ax * bx + ay * by + az * bz);
      cx[e * W + l] = x;
      cy[e * W + l] = y;
      cz[e * W + l] = z;
      hts[e * W + l] = sn > 0 ? value : 0.0;
    }
  }
}

// Face stage: mean vector m of each face's spherical triangle, Cramer's rule
// for its weights, exact signed ray crossings for the winding number.
CAGEX_ALWAYS_INLINE void mvc_faces(const CageGeometry& g, const double* __restrict ux,
                                   const double* __restrict uy, const double* __restrict uz,
                                   const double* __restrict inv_d, const double* __restrict cx,
                                   const double* __restrict cy, const double* __restrict cz,
                                   const double* __restrict hts, double* __restrict w,
                                   double* __restrict crossings, double* __restrict flag) {
  for (int f = 0; f < g.num_faces; ++f) {
    const auto& fe = g.face_edge[f];
    const auto& face = g.faces[f];
    const int e0 = (fe[0] >> 1) * W, e1 = (fe[1] >> 1) * W, e2 = (fe[2] >> 1) * W;
    const double s0 = (fe[0] & 1) ? -1.0 : 1.0, s1 = (fe[1] & 1) ? -1.0 : 1.0,
                 s2 = (fe[2] & 1) ? -1.0 : 1.0;
    const double nx = g.normals[f].x;
    const double ray_sign = nx > 0 ? 1.0 : -1.0;
    const int i0 = face[0] * W, i1 = face[1] * W, i2 = face[2] * W;
    double add0[W], add1[W], add2[W];
    for (int l = 0; l < W; ++l) {
      // c_k = u_k x u_{k+1} in the face's own edge direction.
      const double c0x = s0 * cx[e0 + l], c0y = s0 * cy[e0 + l], c0z = s0 * cz[e0 + l];
      const double c1x = s1 * cx[e1 + l], c1y = s1 * cy[e1 + l], c1z = s1 * cz[e1 + l];
      const double c2x = s2 * cx[e2 + l], c2y = s2 * cy[e2 + l], c2z = s2 * cz[e2 + l];
      const double h0 = hts[e0 + l], h1 = hts[e1 + l], h2 = hts[e2 + l];
      const double mx = h0 * c0x + h1 * c1x + h2 * c2x;
      const double my = h0 * c0y + h1 * c1y + h2 * c2y;
      const double mz = h0 * c0z + h1 * c1z + h2 * c2z;
      const double D = ux[i0 + l] * c1x + uy[i0 + l] * c1y + uz[i0 + l] * c1z;
      // Winding number: the signed ray crossings of mean_value_point (each
      // edge's sign from its canonical direction, 0 counted positive).
      const double q0 = cx[e0 + l] >= 0 ? s0 : -s0;
      const double q1 = cx[e1 + l] >= 0 ? s1 : -s1;
      const double q2 = cx[e2 + l] >= 0 ? s2 : -s2;
      const bool hit = (q0 == q1) & (q1 == q2) & (D * nx > 0);
      crossings[l] += hit ? ray_sign : 0.0;
      flag[l] = D == 0 ? 1.0 : flag[l];  // in the face's plane: scalar code
      const double inv = 1.0 / D;
      add0[l] = (mx * c1x + my * c1y + mz * c1z) * inv * inv_d[i0 + l];
      add1[l] = (mx * c2x + my * c2y + mz * c2z) * inv * inv_d[i1 + l];
      add2[l] = (mx * c0x + my * c0y + mz * c0z) * inv * inv_d[i2 + l];
    }
    for (int l = 0; l < W; ++l) w[i0 + l] += add0[l];
    for (int l = 0; l < W; ++l) w[i1 + l] += add1[l];
    for (int l = 0; l < W; ++l) w[i2 + l] += add2[l];
  }
}

// Mean value coordinates, see mean_value_point (mean_value_coordinates.cpp)
// for the derivation; the steps and their order are the same.
CAGEX_ALWAYS_INLINE unsigned mean_value_body(const CageGeometry& g, const double* X,
                                             BatchScratch& s, double* phi, long ld, int lanes,
                                             double* winding) {
  const int nv = g.num_vertices, ne = static_cast<int>(g.edges.size());
  CAGEX_LOAD_LANES(X);
  double flag[W];
  for (int l = 0; l < W; ++l) flag[l] = 0;
  flag_near_face_planes(g, xs, ys, zs, flag);
  mvc_vertices(g.vertices.data(), nv, xs, ys, zs, s.ax.data(), s.ay.data(), s.az.data(),
               s.r.data(), s.w.data());
  mvc_edges(g.edges.data(), ne, s.ax.data(), s.ay.data(), s.az.data(), s.cx.data(), s.cy.data(),
            s.cz.data(), s.ev.data());
  double crossings[W];
  for (int l = 0; l < W; ++l) crossings[l] = 0;
  mvc_faces(g, s.ax.data(), s.ay.data(), s.az.data(), s.r.data(), s.cx.data(), s.cy.data(),
            s.cz.data(), s.ev.data(), s.w.data(), crossings, flag);
  const double* w = s.w.data();
  double inv_sum[W];
  for (int l = 0; l < W; ++l) inv_sum[l] = 0;
  for (int i = 0; i < nv; ++i) {
    for (int l = 0; l < W; ++l) inv_sum[l] += w[i * W + l];
  }
  for (int l = 0; l < W; ++l) inv_sum[l] = 1.0 / inv_sum[l];
  // Column i of the output holds the lanes' weights of vertex i: one
  // contiguous run of W doubles (straight into the column-major phi).
  if (lanes == W) {
    for (int i = 0; i < nv; ++i) {
      for (int l = 0; l < W; ++l) phi[i * ld + l] = w[i * W + l] * inv_sum[l];
    }
  } else {
    for (int i = 0; i < nv; ++i) {
      for (int l = 0; l < lanes; ++l) phi[i * ld + l] = w[i * W + l] * inv_sum[l];
    }
  }
  for (int l = 0; l < W; ++l) winding[l] = crossings[l];
  return lane_mask(flag);
}

// ---------------------------------------------------------------------------
// Green coordinates, see green_point (green_coordinates.cpp) for the closed
// form. Per edge the log integral L_e and per face the solid angle each cost
// one division (homogeneous Cephes log and atan), no table or branch.


// Exponent field of a positive finite double, as a double (no int->double
// conversion instruction needed: the field is put into the mantissa of 2^52).
CAGEX_ALWAYS_INLINE double exponent_field(std::uint64_t bits) {
  return bits_as<double>((bits >> 52) | 0x4330000000000000ull) - 4503599627370496.0;
}

// The mantissa of a positive finite double, in [1, 2).
CAGEX_ALWAYS_INLINE double mantissa(std::uint64_t bits) {
  return bits_as<double>((bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull);
}

// log(N / D) for positive normal N, D with one division. N = 2^eN mN and
// D = 2^eD mD (mantissas by bit operations), y = mN / mD brought into
// [sqrt(1/2), sqrt(2)] by a factor 2, and Cephes' log (Moshier 1989)
// log y = z + z^3 R(z^2) / S(z^2), z = 2 (y - 1) / (y + 1), evaluated in
// homogeneous form z = a / b; ln 2 split in two parts as in Cephes.
CAGEX_ALWAYS_INLINE double log_ratio(double N, double D) {
  constexpr double R0 = -7.89580278884799154124e-1, R1 = 1.63866645699558079767e1,
                   R2 = -6.41409952958715622951e1;
  constexpr double S0 = -3.56722798256324312549e1, S1 = 3.12093766372244180303e2,
                   S2 = -7.69691943550460008604e2;
  constexpr double kLn2Hi = 0.693359375, kLn2Lo = -2.121944400546905827679e-4;
  const std::uint64_t bn = bits_as<std::uint64_t>(N), bd = bits_as<std::uint64_t>(D);
  double e = exponent_field(bn) - exponent_field(bd);
  double mn = mantissa(bn), md = mantissa(bd);
  const bool up = mn > M_SQRT2 * md;      // y > sqrt(2): y / 2
  const bool down = mn < M_SQRT1_2 * md;  // y < sqrt(1/2): 2 y
  md = up ? 2.0 * md : md;
  mn = down ? 2.0 * mn : mn;
  e = up ? e + 1.0 : down ? e - 1.0 : e;
  const double a = 2.0 * (mn - md), b = mn + md;
  const double a2 = a * a, b2 = b * b, b4 = b2 * b2;
  const double Rh = (R0 * a2 + R1 * b2) * a2 + R2 * b4;                    // R(z^2) b^4
  const double Sh = ((a2 + S0 * b2) * a2 + S1 * b4) * a2 + S2 * b4 * b2;  // S(z^2) b^6
  const double log_y = (a * Sh + a * a2 * Rh) / (b * Sh);
  return (log_y + e * kLn2Lo) + e * kLn2Hi;
}


// Vertex stage of Green coordinates: a_i = v_i - x and r_i = |a_i|.
CAGEX_ALWAYS_INLINE void gc_vertices(const Vec3* __restrict V, int nv, const double* __restrict xs,
                                     const double* __restrict ys, const double* __restrict zs,
                                     double* __restrict ax, double* __restrict ay,
                                     double* __restrict az, double* __restrict r,
                                     double* __restrict w) {
  for (int i = 0; i < nv; ++i) {
    const double vx = V[i].x, vy = V[i].y, vz = V[i].z;
    for (int l = 0; l < W; ++l) {
      const double x = vx - xs[l], y = vy - ys[l], z = vz - zs[l];
      ax[i * W + l] = x;
      ay[i * W + l] = y;
      az[i * W + l] = z;
      r[i * W + l] = std::sqrt(x * x + y * y + z * z);
      w[i * W + l] = 0;
    }
  }
}

// Edge stage: c = a_a x a_b and L_e = log(p_b / p_a), p = r + s written
// without cancellation (rho^2 / (r - s) for s < 0) and the ratio as one
// fraction. Lanes where a p is not a positive normal number (x on the edge's
// line) are flagged for the scalar code.
CAGEX_ALWAYS_INLINE void gc_edges(const std::array<int, 2>* __restrict E, int ne,
                                  const double* __restrict edge_t, const double* __restrict ax,
                                  const double* __restrict ay, const double* __restrict az,
                                  const double* __restrict r, double* __restrict cx,
                                  double* __restrict cy, double* __restrict cz,
                                  double* __restrict L, double* __restrict flag) {
  constexpr double kMin = 2.2250738585072014e-308, kMax = 1.7976931348623157e308;
  for (int e = 0; e < ne; ++e) {
    const int a = E[e][0] * W, b = E[e][1] * W;
    // Unit direction of the edge and 1 / |v_b - v_a|^2 (per cage).
    const double tx = edge_t[4 * e], ty = edge_t[4 * e + 1], tz = edge_t[4 * e + 2],
                 inv_tt = edge_t[4 * e + 3];
    for (int l = 0; l < W; ++l) {
      const double pax = ax[a + l], pay = ay[a + l], paz = az[a + l];
      const double pbx = ax[b + l], pby = ay[b + l], pbz = az[b + l];
      const double x = pay * pbz - paz * pby, y = paz * pbx - pax * pbz, z = pax * pby - pay * pbx;
      cx[e * W + l] = x;
      cy[e * W + l] = y;
      cz[e * W + l] = z;
      const double sa = pax * tx + pay * ty + paz * tz, sb = pbx * tx + pby * ty + pbz * tz;
      const double rho2 = (x * x + y * y + z * z) * inv_tt;
      const double ra = r[a + l], rb = r[b + l];
      // p_a = na / da, p_b = nb / db.
      const double na = sa >= 0 ? ra + sa : rho2, da = sa >= 0 ? 1.0 : ra - sa;
      const double nb = sb >= 0 ? rb + sb : rho2, db = sb >= 0 ? 1.0 : rb - sb;
      const double num = nb * da, den = db * na;
      const bool ok = (num >= kMin) & (num <= kMax) & (den >= kMin) & (den <= kMax);
      const double value = log_ratio(num, den);
      L[e * W + l] = ok ? value : 0.0;
      flag[l] = ok ? flag[l] : 1.0;
    }
  }
}

// Face stage: solid angle, psi = (sum d_e L_e - h Omega) / (4 pi) and
// phi_k += q . c_{k+1} / (8 pi A) with q = Omega n - sum L_e nu_e.
CAGEX_ALWAYS_INLINE void gc_faces(const CageGeometry& g, const double* __restrict ax,
                                  const double* __restrict ay, const double* __restrict az,
                                  const double* __restrict r, const double* __restrict cx,
                                  const double* __restrict cy, const double* __restrict cz,
                                  const double* __restrict L, double* __restrict w,
                                  double* __restrict psi, double* __restrict solid) {
  constexpr double inv4pi = 0.25 / M_PI;
  for (int f = 0; f < g.num_faces; ++f) {
    const auto& fe = g.face_edge[f];
    const auto& face = g.faces[f];
    const int e0 = (fe[0] >> 1) * W, e1 = (fe[1] >> 1) * W, e2 = (fe[2] >> 1) * W;
    const double s0 = (fe[0] & 1) ? -1.0 : 1.0, s1 = (fe[1] & 1) ? -1.0 : 1.0,
                 s2 = (fe[2] & 1) ? -1.0 : 1.0;
    const double nx = g.normals[f].x, ny = g.normals[f].y, nz = g.normals[f].z;
    const auto& nu = g.edge_normals[f];
    const double u0x = nu[0].x, u0y = nu[0].y, u0z = nu[0].z;
    const double u1x = nu[1].x, u1y = nu[1].y, u1z = nu[1].z;
    const double u2x = nu[2].x, u2y = nu[2].y, u2z = nu[2].z;
    const double scale = inv4pi / g.double_area[f];
    const int i0 = face[0] * W, i1 = face[1] * W, i2 = face[2] * W;
    double add0[W], add1[W], add2[W];
    for (int l = 0; l < W; ++l) {
      const double a0x = ax[i0 + l], a0y = ay[i0 + l], a0z = az[i0 + l];
      const double a1x = ax[i1 + l], a1y = ay[i1 + l], a1z = az[i1 + l];
      const double a2x = ax[i2 + l], a2y = ay[i2 + l], a2z = az[i2 + l];
      const double r0 = r[i0 + l], r1 = r[i1 + l], r2 = r[i2 + l];
      const double c0x = s0 * cx[e0 + l], c0y = s0 * cy[e0 + l], c0z = s0 * cz[e0 + l];
      const double c1x = s1 * cx[e1 + l], c1y = s1 * cy[e1 + l], c1z = s1 * cz[e1 + l];
      const double c2x = s2 * cx[e2 + l], c2y = s2 * cy[e2 + l], c2z = s2 * cz[e2 + l];
      const double L0 = L[e0 + l], L1 = L[e1 + l], L2 = L[e2 + l];
      const double h = nx * a0x + ny * a0y + nz * a0z;
      const double d0 = u0x * a0x + u0y * a0y + u0z * a0z;
      const double d1 = u1x * a1x + u1y * a1y + u1z * a1z;
      const double d2 = u2x * a2x + u2y * a2y + u2z * a2z;
      const double D = a0x * c1x + a0y * c1y + a0z * c1z;
      const double den = r0 * r1 * r2 + (a0x * a1x + a0y * a1y + a0z * a1z) * r2 +
                         (a0x * a2x + a0y * a2y + a0z * a2z) * r1 +
                         (a1x * a2x + a1y * a2y + a1z * a2z) * r0;
      const double omega = 2.0 * atan2_one_division(D, den);
      solid[l] += omega;
      psi[f * W + l] = (d0 * L0 + d1 * L1 + d2 * L2 - h * omega) * inv4pi;
      const double qx = omega * nx - (L0 * u0x + L1 * u1x + L2 * u2x);
      const double qy = omega * ny - (L0 * u0y + L1 * u1y + L2 * u2y);
      const double qz = omega * nz - (L0 * u0z + L1 * u1z + L2 * u2z);
      add0[l] = (qx * c1x + qy * c1y + qz * c1z) * scale;
      add1[l] = (qx * c2x + qy * c2y + qz * c2z) * scale;
      add2[l] = (qx * c0x + qy * c0y + qz * c0z) * scale;
    }
    for (int l = 0; l < W; ++l) w[i0 + l] += add0[l];
    for (int l = 0; l < W; ++l) w[i1 + l] += add1[l];
    for (int l = 0; l < W; ++l) w[i2 + l] += add2[l];
  }
}

CAGEX_ALWAYS_INLINE unsigned green_body(const CageGeometry& g, const double* X, BatchScratch& s,
                                        double* phi, double* psi, long ld, int lanes,
                                        double* winding) {
  const int nv = g.num_vertices, nf = g.num_faces, ne = static_cast<int>(g.edges.size());
  CAGEX_LOAD_LANES(X);
  double flag[W];
  for (int l = 0; l < W; ++l) flag[l] = 0;
  flag_near_face_planes(g, xs, ys, zs, flag);
  gc_vertices(g.vertices.data(), nv, xs, ys, zs, s.ax.data(), s.ay.data(), s.az.data(),
              s.r.data(), s.w.data());
  gc_edges(g.edges.data(), ne, s.edge_t.data(), s.ax.data(), s.ay.data(), s.az.data(),
           s.r.data(), s.cx.data(), s.cy.data(), s.cz.data(), s.ev.data(), flag);
  double solid[W];
  for (int l = 0; l < W; ++l) solid[l] = 0;
  gc_faces(g, s.ax.data(), s.ay.data(), s.az.data(), s.r.data(), s.cx.data(), s.cy.data(),
           s.cz.data(), s.ev.data(), s.w.data(), s.fv.data(), solid);
  constexpr double inv4pi = 0.25 / M_PI;
  double wind[W];
  for (int l = 0; l < W; ++l) {
    wind[l] = solid[l] * inv4pi;
    flag[l] = wind[l] < 0.5 ? 1.0 : flag[l];  // outside: the formula does not hold
  }
  const double* w = s.w.data();
  const double* fv = s.fv.data();
  if (lanes == W) {
    for (int i = 0; i < nv; ++i) {
      for (int l = 0; l < W; ++l) phi[i * ld + l] = w[i * W + l];
    }
    for (int f = 0; f < nf; ++f) {
      for (int l = 0; l < W; ++l) psi[f * ld + l] = fv[f * W + l];
    }
  } else {
    for (int i = 0; i < nv; ++i) {
      for (int l = 0; l < lanes; ++l) phi[i * ld + l] = w[i * W + l];
    }
    for (int f = 0; f < nf; ++f) {
      for (int l = 0; l < lanes; ++l) psi[f * ld + l] = fv[f * W + l];
    }
  }
  for (int l = 0; l < W; ++l) winding[l] = wind[l];
  return lane_mask(flag);
}

unsigned green_generic(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                       double* psi, long ld, int lanes, double* winding) {
  return green_body(g, X, s, phi, psi, ld, lanes, winding);
}

unsigned mean_value_generic(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                            long ld, int lanes, double* winding) {
  return mean_value_body(g, X, s, phi, ld, lanes, winding);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define CAGEX_BATCH_X86 1
__attribute__((target("arch=x86-64-v3"))) unsigned mean_value_avx2(
    const CageGeometry& g, const double* X, BatchScratch& s, double* phi, long ld,
    int lanes, double* winding) {
  return mean_value_body(g, X, s, phi, ld, lanes, winding);
}

__attribute__((target("arch=x86-64-v4,prefer-vector-width=512"))) unsigned mean_value_avx512(
    const CageGeometry& g, const double* X, BatchScratch& s, double* phi, long ld,
    int lanes, double* winding) {
  return mean_value_body(g, X, s, phi, ld, lanes, winding);
}

__attribute__((target("arch=x86-64-v3"))) unsigned green_avx2(
    const CageGeometry& g, const double* X, BatchScratch& s, double* phi, double* psi,
    long ld, int lanes, double* winding) {
  return green_body(g, X, s, phi, psi, ld, lanes, winding);
}

__attribute__((target("arch=x86-64-v4,prefer-vector-width=512"))) unsigned green_avx512(
    const CageGeometry& g, const double* X, BatchScratch& s, double* phi, double* psi,
    long ld, int lanes, double* winding) {
  return green_body(g, X, s, phi, psi, ld, lanes, winding);
}
#endif

}  // namespace

BatchScratch::BatchScratch(const CageGeometry& g) {
  const std::size_t nv = g.num_vertices, ne = g.edges.size(), nf = g.num_faces;
  // Sizes in doubles, each rounded up to a whole cache line (8 doubles).
  auto line = [](std::size_t n) { return (n + 7) / 8 * 8; };
  const std::size_t total = 5 * line(nv * W) + 4 * line(ne * W) + line(nf * W) + line(4 * ne);
  storage_.reset(new double[total + 8]);  // uninitialised
  double* next = storage_.get();
  next += (8 - (reinterpret_cast<std::uintptr_t>(next) / sizeof(double)) % 8) % 8;  // 64-byte aligned
  auto take = [&](Array& a, std::size_t n) {
    a.p = next;
    next += line(n);
  };
  take(ax, nv * W);
  take(ay, nv * W);
  take(az, nv * W);
  take(r, nv * W);
  take(w, nv * W);
  take(cx, ne * W);
  take(cy, ne * W);
  take(cz, ne * W);
  take(ev, ne * W);
  take(fv, nf * W);
  take(edge_t, 4 * ne);
  for (std::size_t e = 0; e < ne; ++e) {
    const Vec3 t = g.vertices[g.edges[e][1]] - g.vertices[g.edges[e][0]];
    const double tt = dot(t, t);
    const double inv_len = 1.0 / std::sqrt(tt);
    edge_t.p[4 * e] = t.x * inv_len;
    edge_t.p[4 * e + 1] = t.y * inv_len;
    edge_t.p[4 * e + 2] = t.z * inv_len;
    edge_t.p[4 * e + 3] = 1.0 / tt;
  }
}

bool batch_isa_supported(BatchIsa isa) {
  switch (isa) {
    case BatchIsa::Generic: return true;
#ifdef CAGEX_BATCH_X86
    // The whole micro-architecture level the variant was compiled for.
    case BatchIsa::Avx2: return __builtin_cpu_supports("x86-64-v3") != 0;
    case BatchIsa::Avx512: return __builtin_cpu_supports("x86-64-v4") != 0;
#else
    default: return false;
#endif
  }
  return false;
}

BatchIsa best_batch_isa() {
  static const BatchIsa best = [] {
    if (const char* env = std::getenv("CAGEX_BATCH_ISA")) {
      const std::string want(env);
      for (BatchIsa isa : {BatchIsa::Generic, BatchIsa::Avx2, BatchIsa::Avx512}) {
        if (want == to_string(isa) && batch_isa_supported(isa)) return isa;
      }
    }
    if (batch_isa_supported(BatchIsa::Avx512)) return BatchIsa::Avx512;
    if (batch_isa_supported(BatchIsa::Avx2)) return BatchIsa::Avx2;
    return BatchIsa::Generic;
  }();
  return best;
}

const char* to_string(BatchIsa isa) {
  switch (isa) {
    case BatchIsa::Generic: return "generic";
    case BatchIsa::Avx2: return "avx2";
    case BatchIsa::Avx512: return "avx512";
  }
  return "generic";
}

unsigned mean_value_batch(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                          long ld, int lanes, double* winding, BatchIsa isa) {
#ifdef CAGEX_BATCH_X86
  if (isa == BatchIsa::Avx512) return mean_value_avx512(g, X, s, phi, ld, lanes, winding);
  if (isa == BatchIsa::Avx2) return mean_value_avx2(g, X, s, phi, ld, lanes, winding);
#endif
  (void)isa;
  return mean_value_generic(g, X, s, phi, ld, lanes, winding);
}

unsigned green_batch(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                     double* psi, long ld, int lanes, double* winding, BatchIsa isa) {
#ifdef CAGEX_BATCH_X86
  if (isa == BatchIsa::Avx512) return green_avx512(g, X, s, phi, psi, ld, lanes, winding);
  if (isa == BatchIsa::Avx2) return green_avx2(g, X, s, phi, psi, ld, lanes, winding);
#endif
  (void)isa;
  return green_generic(g, X, s, phi, psi, ld, lanes, winding);
}

}  // namespace cagex::coords_internal
