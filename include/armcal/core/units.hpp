// armcal/core/units.hpp — the unit constants, defined once.
//
// Inside the library everything is SI (metres, radians; docs/conventions.md). Degrees and
// millimetres appear only at the edges — option values, console tables, report figures — and
// convert through these constants, never through a local `kDeg` whose direction a reader has to
// look up:
//
//   const double q_rad = q_deg * armcal::units::kRadPerDeg;
//   const double shown_deg = q_rad * armcal::units::kDegPerRad;
//   const double shown_mm = p_m * armcal::units::kMmPerM;
//
// radiansFromDegrees/degreesFromRadians round as `x * M_PI / 180` and `x * 180 / M_PI` do (the
// product first): where a value written that way reaches an output, they keep it bit for bit.
#pragma once

namespace armcal::units {

/// π to double precision.
inline constexpr double kPi = 3.14159265358979323846;
/// Radians per degree (π/180): degrees × kRadPerDeg = radians.
inline constexpr double kRadPerDeg = kPi / 180.0;
/// Degrees per radian (180/π): radians × kDegPerRad = degrees.
inline constexpr double kDegPerRad = 180.0 / kPi;
/// Degrees to radians computed as deg·π/180, in that order: the rounding of the `deg * M_PI / 180`
/// that option readers wrote, kept so that their values (and every output made from them) stay
/// bit for bit what they were; deg × kRadPerDeg can differ from it in the last bit.
inline constexpr double radiansFromDegrees(double deg) { return deg * kPi / 180.0; }
/// Radians to degrees computed as rad·180/π, in that order (the rounding of `rad * 180 / M_PI`);
/// rad × kDegPerRad can differ from it in the last bit.
inline constexpr double degreesFromRadians(double rad) { return rad * 180.0 / kPi; }
/// Millimetres per metre: metres × kMmPerM = millimetres.
inline constexpr double kMmPerM = 1000.0;

}  // namespace armcal::units
