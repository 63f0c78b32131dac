// Private to cagex_coords: elementary functions for the per-point kernels.
#pragma once

#include <cmath>

namespace cagex::coords_internal {

// atan2(y, x) for y >= 0, accurate to about 1 ulp (Cephes atan: range
// reduction to |t| <= 0.66 and a 4/5 rational approximation, Moshier 1989),
// several times faster than the libm call in the per-edge and per-face loops.
inline double atan_nonneg(double t) {  // t >= 0
  constexpr double P0 = -8.750608600031904122785e-1, P1 = -1.615753718733365076637e1,
                   P2 = -7.500855792314704667340e1, P3 = -1.228866684490136173410e2,
                   P4 = -6.485021904942025371773e1;
  constexpr double Q0 = 2.485846490142306297962e1, Q1 = 1.650270098316988542046e2,
                   Q2 = 4.328810604912902668951e2, Q3 = 4.853903996359136964868e2,
                   Q4 = 1.945506571482613964425e2;
  constexpr double kMoreBits = 6.123233995736765886130e-17;
  double y, x, extra;
  if (t > 2.41421356237309504880) {  // tan(3 pi / 8)
    y = M_PI_2, x = -1.0 / t, extra = kMoreBits;
  } else if (t <= 0.66) {
    y = 0, x = t, extra = 0;
  } else {
    y = M_PI_4, x = (t - 1.0) / (t + 1.0), extra = 0.5 * kMoreBits;
  }
  const double z = x * x;
  const double p = (((P0 * z + P1) * z + P2) * z + P3) * z + P4;
  const double q = ((((z + Q0) * z + Q1) * z + Q2) * z + Q3) * z + Q4;
  return y + (x * z * p / q + x + extra);
}
inline double atan2_fast(double y, double x) {  // any signs, like std::atan2 away from +-0
  const double ay = std::abs(y);
  double r;
  if (x > 0) {
    r = atan_nonneg(ay / x);
  } else if (x < 0) {
    r = M_PI - atan_nonneg(ay / -x);
  } else {
    r = ay > 0 ? M_PI_2 : 0.0;
  }
  return y < 0 ? -r : r;
}

}  // namespace cagex::coords_internal
