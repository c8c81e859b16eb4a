#include "armcal/report/nice_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace armcal::plot {

double niceNumber(double x, bool round) {
  if (!std::isfinite(x) || x <= 0.0) return 1.0;
  const double exponent = std::floor(std::log10(x));
  const double pow10 = std::pow(10.0, exponent);
  const double fraction = x / pow10;  // in [1, 10)
  double nice;
  if (round) {
    nice = fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0;
  } else {
    nice = fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0;
  }
  return nice * pow10;
}

namespace {

// Makes [lo, hi] finite, ordered and of non-zero width.
void sanitiseRange(double& lo, double& hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    if (std::isfinite(lo))
      hi = lo;
    else if (std::isfinite(hi))
      lo = hi;
    else {
      lo = 0.0;
      hi = 1.0;
    }
  }
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi)) || hi == lo) {
    const double half = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= half;
    hi += half;
  }
}

int decimalsFor(double step) { return std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))); }

// Removes the floating-point noise of k·step (0.30000000000000004 → 0.3).
double cleanMultiple(long long k, double step, int decimals) {
  const double v = static_cast<double>(k) * step;
  if (decimals > 15) return v;
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

NiceTicks makeTicks(double lo, double hi, int target, bool loose) {
  sanitiseRange(lo, hi);
  target = std::max(2, target);
  NiceTicks t;
  // Heckbert first rounds the span up to a nice number, which can halve the tick count (a span of
  // 11 becomes 20, step 5: four ticks for a target of six); rounding span / (target − 1) directly
  // keeps the count near the target.
  t.step = niceNumber((hi - lo) / (target - 1), true);
  // Too few ticks inside a fixed range: step down once (5 → 2 → 1 sequence).
  if (!loose) {
    while (std::floor(hi / t.step + 1e-9) - std::ceil(lo / t.step - 1e-9) + 1 < std::max(2, target / 2)) {
      const double smaller = niceNumber(t.step * 0.45, true);
      if (!(smaller < t.step)) break;
      t.step = smaller;
    }
  }
  t.decimals = decimalsFor(t.step);
  long long k0, k1;
  if (loose) {
    k0 = static_cast<long long>(std::floor(lo / t.step + 1e-9));
    k1 = static_cast<long long>(std::ceil(hi / t.step - 1e-9));
    t.lo = cleanMultiple(k0, t.step, t.decimals);
    t.hi = cleanMultiple(k1, t.step, t.decimals);
  } else {
    k0 = static_cast<long long>(std::ceil(lo / t.step - 1e-9));
    k1 = static_cast<long long>(std::floor(hi / t.step + 1e-9));
    t.lo = lo;
    t.hi = hi;
  }
  for (long long k = k0; k <= k1 && t.values.size() < 1000; ++k) {
    t.values.push_back(cleanMultiple(k, t.step, t.decimals));
  }
  return t;
}

}  // namespace

NiceTicks niceTicks(double lo, double hi, int target) { return makeTicks(lo, hi, target, true); }

NiceTicks niceTicksWithin(double lo, double hi, int target) { return makeTicks(lo, hi, target, false); }

std::string NiceTicks::format(double value) const {
  char buf[64];
  const double mag = std::max(std::abs(lo), std::abs(hi));
  if (mag >= 1e6 || (step < 1e-4 && mag < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.3g", value);
  } else {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  std::string s = buf;
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) {
    // "-0.0" and friends: print without the sign.
    if (!s.empty() && s[0] == '-') s.erase(0, 1);
  }
  if (!s.empty() && s[0] == '-') s.replace(0, 1, "\u2212");
  return s;
}

}  // namespace armcal::plot
