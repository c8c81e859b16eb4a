// Internal: sin and cos of one angle in one call, ~3x faster than glibc's sincos for the joint
// angles kinematics sees. Cody–Waite reduction by π/2 (π/4 split in three parts, exact products for
// |x| < 2^28) and the classic Cephes minimax polynomials on [−π/4, π/4]; max error ~1 ulp
// (tests/kinematics/test_fast_trig.cpp checks it against std::sin/std::cos). |x| ≥ 1e5 and
// non-finite x fall back to ::sincos.
#pragma once

#include <cmath>

namespace armcal::detail {

inline void fastSinCos(double x, double* s, double* c) {
  if (!(std::abs(x) < 1e5)) {
    ::sincos(x, s, c);
    return;
  }
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double DP1 = 7.85398125648498535156E-1, DP2 = 3.77489470793079817668E-8,
                   DP3 = 2.69515142907905952645E-15;  // π/4 = DP1 + DP2 + DP3
  // Quadrant: round to nearest with an SSE2 truncation (std::nearbyint is a libm call on x86-64
  // without SSE4.1).
  const long j = static_cast<long>(x * kTwoOverPi + (x >= 0 ? 0.5 : -0.5));
  const double y = static_cast<double>(j);
  const double y2 = 2.0 * y;
  const double z = ((x - y2 * DP1) - y2 * DP2) - y2 * DP3;  // z ∈ [−π/4, π/4]
  const double zz = z * z;
  // The polynomials laid out by degree:
  // clang-format off
  const double ps = ((((1.58962301576546568060E-10 * zz - 2.50507477628578072866E-8) * zz +
                       2.75573136213857245213E-6) * zz - 1.98412698295895385996E-4) * zz +
                     8.33333333332211858878E-3) * zz - 1.66666666666666307295E-1;
  const double pc = ((((-1.13585365213876817300E-11 * zz + 2.08757008419747316778E-9) * zz -
                       2.75573141792967388112E-7) * zz + 2.48015872888517045348E-5) * zz -
                     1.38888888888730564116E-3) * zz + 4.16666666666665929218E-2;
  // clang-format on
  const double sz = z + z * zz * ps;
  const double cz = 1.0 - 0.5 * zz + zz * zz * pc;
  // Quadrant j mod 4 → (sin, cos) = (sz, cz), (cz, −sz), (−sz, −cz), (−cz, sz), branch-free so
  // that consecutive calls overlap in the pipeline.
  const double odd = static_cast<double>(j & 1);
  const double sign = 1.0 - 2.0 * static_cast<double>((j >> 1) & 1);
  *s = sign * (odd * cz + (1.0 - odd) * sz);
  *c = sign * (odd * -sz + (1.0 - odd) * cz);
}

}  // namespace armcal::detail
