// Private to cagex_coords: constants of the elementary functions used by the
// per-point kernels.
#pragma once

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
