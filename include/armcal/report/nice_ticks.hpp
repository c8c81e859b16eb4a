// armcal/report/nice_ticks.hpp — "nice numbers" for axis ticks (Heckbert, Graphics Gems I, 1990).
//
// An axis reads well when its ticks are round numbers: steps of 1, 2 or 5 times a power of ten,
// tick values that are whole multiples of the step, and labels with just enough decimals to tell
// neighbours apart. `niceTicks` chooses such ticks for a data range and widens the range to the
// outermost ticks ("loose" labelling, for axes that follow the data); `niceTicksWithin` keeps a
// fixed range (e.g. an image's pixel extent) and returns only the ticks inside it.
//
//   armcal::plot::NiceTicks t = armcal::plot::niceTicks(0.013, 0.987);  // 0, 0.2, ..., 1; step 0.2
//   for (double v : t.values) label(t.format(v));                        // "0.0", "0.2", ... "1.0"
//
// Degenerate input never throws: a zero-width range is widened around its value, non-finite bounds
// fall back to [0, 1].
#pragma once

#include <string>
#include <vector>

namespace armcal::plot {

/// Tick positions for one axis, in data units.
struct NiceTicks {
  double lo = 0.0;             ///< Lower end of the axis (data units).
  double hi = 1.0;             ///< Upper end of the axis (data units).
  double step = 0.2;           ///< Distance between ticks: 1, 2 or 5 × 10^k.
  int decimals = 1;            ///< Decimals that tell neighbouring ticks apart (0 for integers).
  std::vector<double> values;  ///< Tick values in increasing order, each a whole multiple of step.

  /// A tick label: `decimals` fixed decimals, or %g-style for very large/small magnitudes; a
  /// negative value uses the typographic minus sign (U+2212) so labels align.
  std::string format(double value) const;
};

/// The nice number near `x` > 0: 1, 2, 5 or 10 × 10^k; rounded to the nearest when `round`, else
/// the smallest nice number ≥ x (Heckbert's niceNum). Returns 1 for non-finite or non-positive x.
double niceNumber(double x, bool round);

/// Loose labelling of [lo, hi] with about `target` ticks (≥ 2): the returned range is widened to
/// the outermost ticks, which enclose [lo, hi]. Swaps lo/hi when reversed.
NiceTicks niceTicks(double lo, double hi, int target = 6);

/// Ticks inside the fixed range [lo, hi] (not widened), about `target` of them.
NiceTicks niceTicksWithin(double lo, double hi, int target = 6);

}  // namespace armcal::plot
