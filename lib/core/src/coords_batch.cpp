// Batched (SIMD) mean value and Green coordinate kernels: the same
// mathematics as mean_value_coordinates.cpp (Ju et al. 2005 in the vector form
// of Floater et al. 2005) and green_coordinates.cpp (Lipman et al. 2008 in
// closed form), for kBatch points at once. See coords_batch.h.
//
// Each kernel body is an always-inline function of plain loops over the
// lanes; thin wrappers compile it for the generic target, for AVX2 + FMA
// (x86-64-v3) and for AVX-512 (x86-64-v4), and the caller picks one with
// best_batch_isa() (__builtin_cpu_supports). Selects instead of branches in
// the lane loops; points needing the exact boundary treatment are flagged and
// left to the scalar kernels.
#include "coords_batch.h"

#include <cmath>
#include <cstdlib>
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
                                             BatchScratch& s, double* phi, long phi_stride,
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
  const unsigned mask = lane_mask(flag);
  for (int l = 0; l < W; ++l) {
    if (mask & (1u << l)) continue;
    double* row = phi + l * phi_stride;
    for (int i = 0; i < nv; ++i) row[i] = w[i * W + l] * inv_sum[l];
    winding[l] = crossings[l];
  }
  return mask;
}

unsigned mean_value_generic(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                            long phi_stride, double* winding) {
  return mean_value_body(g, X, s, phi, phi_stride, winding);
}

#if defined(__GNUC__) && defined(__x86_64__)
#define CAGEX_BATCH_X86 1
__attribute__((target("arch=x86-64-v3"))) unsigned mean_value_avx2(
    const CageGeometry& g, const double* X, BatchScratch& s, double* phi, long phi_stride,
    double* winding) {
  return mean_value_body(g, X, s, phi, phi_stride, winding);
}

__attribute__((target("arch=x86-64-v4,prefer-vector-width=512"))) unsigned mean_value_avx512(
    const CageGeometry& g, const double* X, BatchScratch& s, double* phi, long phi_stride,
    double* winding) {
  return mean_value_body(g, X, s, phi, phi_stride, winding);
}
#endif

}  // namespace

BatchScratch::BatchScratch(const CageGeometry& g)
    : ax(g.num_vertices * W), ay(g.num_vertices * W), az(g.num_vertices * W),
      r(g.num_vertices * W), cx(g.edges.size() * W), cy(g.edges.size() * W),
      cz(g.edges.size() * W), ev(g.edges.size() * W), w(g.num_vertices * W) {}

bool batch_isa_supported(BatchIsa isa) {
  switch (isa) {
    case BatchIsa::Generic: return true;
#ifdef CAGEX_BATCH_X86
    case BatchIsa::Avx2Fma:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
             __builtin_cpu_supports("bmi2");
    case BatchIsa::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
             batch_isa_supported(BatchIsa::Avx2Fma);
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
      for (BatchIsa isa : {BatchIsa::Generic, BatchIsa::Avx2Fma, BatchIsa::Avx512}) {
        if (want == to_string(isa) && batch_isa_supported(isa)) return isa;
      }
    }
    if (batch_isa_supported(BatchIsa::Avx512)) return BatchIsa::Avx512;
    if (batch_isa_supported(BatchIsa::Avx2Fma)) return BatchIsa::Avx2Fma;
    return BatchIsa::Generic;
  }();
  return best;
}

const char* to_string(BatchIsa isa) {
  switch (isa) {
    case BatchIsa::Generic: return "generic";
    case BatchIsa::Avx2Fma: return "avx2";
    case BatchIsa::Avx512: return "avx512";
  }
  return "generic";
}

unsigned mean_value_batch(const CageGeometry& g, const double* X, BatchScratch& s, double* phi,
                          long phi_stride, double* winding, BatchIsa isa) {
#ifdef CAGEX_BATCH_X86
  if (isa == BatchIsa::Avx512) return mean_value_avx512(g, X, s, phi, phi_stride, winding);
  if (isa == BatchIsa::Avx2Fma) return mean_value_avx2(g, X, s, phi, phi_stride, winding);
#endif
  (void)isa;
  return mean_value_generic(g, X, s, phi, phi_stride, winding);
}

}  // namespace cagex::coords_internal
