// armcal/report/display_units.hpp — the units a table or a console line shows lengths and angles in.
//
// Inside the library every value is SI (metres, radians: docs/conventions.md). What a user reads
// is in the units of the command's choices (docs/cli.md): radians unless `--deg`, metres unless
// `--mm`; a documented file may have fixed units of its own (identify's parameters.csv: mm, deg).
// A table writer takes a DisplayUnits, converts with it and names its unit in every header:
//
//   const armcal::DisplayUnits u{armcal::LengthUnit::kMm, armcal::AngleUnit::kDeg};
//   t.addColumn("x", u.lengthName(), u.lengthDecimals(3)).addColumn("yaw", u.angleName(), u.angleDecimals(4));
//   t.addRow({u.length(x_m), u.angle(yaw_rad)});
#pragma once

#include <string>

#include "armcal/core/units.hpp"

namespace armcal {

/// Angle unit of a table's columns.
enum class AngleUnit { kRad, kDeg };

/// Length unit of a table's columns.
enum class LengthUnit { kM, kMm };

/// The units lengths and angles are shown in (the values themselves are SI).
struct DisplayUnits {
  LengthUnit length_unit = LengthUnit::kM;  ///< Metres (default) or millimetres.
  AngleUnit angle_unit = AngleUnit::kRad;   ///< Radians (default) or degrees.

  /// `m` metres in the shown length unit.
  double length(double m) const { return length_unit == LengthUnit::kMm ? m * units::kMmPerM : m; }
  /// `rad` radians in the shown angle unit (degrees as rad / kRadPerDeg, to the last bit what
  /// identify's files held before this type).
  double angle(double rad) const { return angle_unit == AngleUnit::kDeg ? rad / units::kRadPerDeg : rad; }
  /// "m" or "mm".
  std::string lengthName() const { return length_unit == LengthUnit::kMm ? "mm" : "m"; }
  /// "rad" or "deg".
  std::string angleName() const { return angle_unit == AngleUnit::kDeg ? "deg" : "rad"; }
  /// Decimals for lengths, given those for millimetres: 3 more in metres (the same resolution).
  int lengthDecimals(int mm_decimals) const { return length_unit == LengthUnit::kMm ? mm_decimals : mm_decimals + 3; }
  /// Decimals for angles, given those for degrees: 2 more in radians (a finer resolution than
  /// the degrees', 1e-6 rad ≈ 6e-5 deg).
  int angleDecimals(int deg_decimals) const { return angle_unit == AngleUnit::kDeg ? deg_decimals : deg_decimals + 2; }
  /// A value whose SI unit is `si` ("m", "rad"; any other unit, e.g. "px", as is) in the shown units.
  double shown(double value, const std::string& si) const {
    return si == "m" ? length(value) : si == "rad" ? angle(value) : value;
  }
  /// The name of `si` in the shown units ("m" → lengthName(), "rad" → angleName(), else `si`).
  std::string shownName(const std::string& si) const {
    return si == "m" ? lengthName() : si == "rad" ? angleName() : si;
  }
};

}  // namespace armcal
