// Private to cagex_coords: constants of the elementary functions used by the
// per-point kernels, and the branch-free half-angle factor shared by the
// scalar and the batched (SIMD) mean value kernels.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

// Forces inlining into the ISA-specific batch kernels (coords_batch.cpp), so
// that the helpers are compiled for the caller's target (AVX2, AVX-512).
#if defined(__GNUC__)
#define CAGEX_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define CAGEX_ALWAYS_INLINE inline
#endif

namespace cagex::coords_internal::cephes_atan {

// Cephes atan (Moshier 1989): range reduction to |t| <= 0.66 and a 4/5
// rational approximation, accurate to about 1 ulp. The kernels of
// mean_value_coordinates.cpp and green_coordinates.cpp evaluate it in
// homogeneous form (numerator and denominator of the reduced argument kept
// apart) so that the atan, the quadrant fold and the division by the sine
// share one division.
constexpr double P0 = -8.750608600031904122785e-1, P1 = -1.615753718733365076637e1,
                 P2 = -7.500855792314704667340e1, P3 = -1.228866684490136173410e2,
                 P4 = -6.485021904942025371773e1;
constexpr double Q0 = 2.485846490142306297962e1, Q1 = 1.650270098316988542046e2,
                 Q2 = 4.328810604912902668951e2, Q3 = 4.853903996359136964868e2,
                 Q4 = 1.945506571482613964425e2;
constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
constexpr double kTan3PiOver8 = 2.41421356237309504880;
constexpr double kReduceBelow = 0.66;

}  // namespace cagex::coords_internal::cephes_atan

namespace cagex::coords_internal {

// theta / (2 sin theta) for theta = atan2(sn, c) in (0, pi], sn > 0: the factor
// that turns u_a x u_b into theta/2 n_e (mean value coordinates, Floater et
// al. 2005, Sec. 3). Cephes' atan in homogeneous form with the reduced
// argument N / Dn, so that atan, the quadrant fold and the division by
// sin theta share one division (instead of four). No branches (selects only),
// so that a loop over points of it vectorises.
CAGEX_ALWAYS_INLINE double half_angle_over_sine(double sn, double c) {
  using namespace cephes_atan;
  const double ax = std::abs(c);
  const bool big = sn > kTan3PiOver8 * ax;  // sn / |c| > tan(3 pi / 8)
  const bool small = sn <= kReduceBelow * ax;
  const double N = big ? -ax : small ? sn : sn - ax;
  const double Dn = big ? sn : small ? ax : sn + ax;
  const double base = big ? M_PI_2 + kMoreBits : small ? 0.0 : M_PI_4 + 0.5 * kMoreBits;
  const double N2 = N * N, d2 = Dn * Dn;
  const double d4 = d2 * d2, d6 = d4 * d2, d8 = d4 * d4, d10 = d8 * d2;
  const double p = (((P0 * N2 + P1 * d2) * N2 + P2 * d4) * N2 + P3 * d6) * N2 + P4 * d8;
  const double q = ((((N2 + Q0 * d2) * N2 + Q1 * d4) * N2 + Q2 * d6) * N2 + Q3 * d8) * N2 + Q4 * d10;
  // atan(sn / |c|) = base + (N q + N N2 p) / (Dn q); theta = that, or pi - that for c < 0.
  const double frac_num = N * q + N * N2 * p;
  const double den = Dn * q;
  const double numerator = c >= 0 ? base * den + frac_num : (M_PI - base) * den - frac_num;
  return numerator / (2.0 * sn * den);
}

// The bits of from reinterpreted as a To of the same size.
template <typename To, typename From>
CAGEX_ALWAYS_INLINE To bits_as(From from) {
  static_assert(sizeof(To) == sizeof(From));
  To to;
  std::memcpy(&to, &from, sizeof(To));
  return to;
}

// atan2(y, x) of finite arguments with one division: Cephes' atan in
// homogeneous form on the reduced argument N / Dn, then the quadrant fold
// (Green coordinates' solid angles; about 10x more accurate near a face than
// acos). Branch-free, so that a loop over points of it vectorises; the
// arguments are scaled to O(1) by a power of two (exact, by bit operations) so
// that the degree-10 terms neither overflow nor underflow.
CAGEX_ALWAYS_INLINE double atan2_one_division(double y, double x) {
  using namespace cephes_atan;
  const double ax = std::abs(x), ay = std::abs(y);
  const bool big = ay > kTan3PiOver8 * ax;
  const bool small = ay <= kReduceBelow * ax;
  const double N = big ? -ax : small ? ay : ay - ax;
  const double Dn = big ? ay : small ? ax : ay + ax;
  const double base = big ? M_PI_2 + kMoreBits : small ? 0.0 : M_PI_4 + 0.5 * kMoreBits;
  const std::uint64_t top = bits_as<std::uint64_t>(ax > ay ? ax : ay) >> 52;  // exponent field
  const double scale = bits_as<double>((2046ull - top) << 52);  // 2^(1023 - e): |args| ~ 1
  const double Ns = N * scale, Ds = Dn * scale;
  const double N2 = Ns * Ns, d2 = Ds * Ds;
  const double d4 = d2 * d2, d6 = d4 * d2, d8 = d4 * d4, d10 = d8 * d2;
  const double p = (((P0 * N2 + P1 * d2) * N2 + P2 * d4) * N2 + P3 * d6) * N2 + P4 * d8;
  const double q = ((((N2 + Q0 * d2) * N2 + Q1 * d4) * N2 + Q2 * d6) * N2 + Q3 * d8) * N2 + Q4 * d10;
  const double r = base + (Ns * q + Ns * N2 * p) / (Ds * q);  // atan(ay / ax)
  const double theta = x >= 0 ? r : M_PI - r;
  const double signed_theta = y < 0 ? -theta : theta;
  return ((ax == 0) & (ay == 0)) ? 0.0 : signed_theta;
}

}  // namespace cagex::coords_internal
