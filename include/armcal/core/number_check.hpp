// armcal/core/number_check.hpp — one way to check a number from the user, one message style.
//
// Every numeric option and config field is checked at entry: finite, inside its range, in the
// unit the user was told. A NumberRange says what is expected, and the message of a refusal is
// always "<name>: expected <what>, got <value>", e.g.
//
//   --pixel-sigma: expected a finite number > 0 and <= 100 [px], got 0
//   run.yaml: identify.joint_sigma_deg: expected a finite number >= 0 [deg], got -1
//
//   armcal::requireNumber("--pixel-sigma", o.pixel_sigma, armcal::NumberRange::positive("px").upTo(100));
//
// The CLI wraps the same ranges as CLI11 validators (apps/armcal/option_checks.hpp), so an option
// is refused while parsing, before any file is read.
#pragma once

#include <limits>
#include <optional>
#include <string>

namespace armcal {

/// An accepted interval of finite numbers with its unit, for messages (see the header comment).
struct NumberRange {
  double lo = -std::numeric_limits<double>::infinity();  ///< Lower bound.
  double hi = std::numeric_limits<double>::infinity();   ///< Upper bound.
  bool lo_open = false;                                  ///< lo itself is refused.
  bool hi_open = false;                                  ///< hi itself is refused.
  bool integer = false;                                  ///< Whole numbers only.
  std::string unit;                                      ///< "px", "m", "deg", "" for none.

  /// Any finite number.
  static NumberRange finite(const std::string& unit = "");
  /// > 0.
  static NumberRange positive(const std::string& unit = "");
  /// >= 0.
  static NumberRange nonNegative(const std::string& unit = "");
  /// [lo, hi].
  static NumberRange between(double lo, double hi, const std::string& unit = "");
  /// Whole numbers in [lo, hi].
  static NumberRange count(double lo, double hi = std::numeric_limits<double>::infinity());
  /// The same range with an upper bound hi (inclusive).
  NumberRange upTo(double hi) const;

  /// "a finite number > 0 and <= 100 [px]".
  std::string describe() const;
  /// True when `v` is finite and inside.
  bool contains(double v) const;
};

/// Throws InputError "<name>: expected <range>, got <value>" unless `range.contains(value)`.
void requireNumber(const std::string& name, double value, const NumberRange& range);

/// The refusal message for `text` (parsed as a number) against `range`, or nullopt when accepted.
/// Used by the CLI's validators; "nan", "inf", "1e999" and trailing garbage are refused.
std::optional<std::string> checkNumberText(const std::string& text, const NumberRange& range);

/// Shortest round-trip text of `v` for messages ("0.2", "1e-300", "nan").
std::string numberText(double v);

}  // namespace armcal
