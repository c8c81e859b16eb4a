// The "nice numbers" tick algorithm: steps of 1/2/5 × 10^k, ticks enclose or stay inside the range.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "armcal/report/nice_ticks.hpp"

using namespace armcal::plot;

namespace {
bool isNiceStep(double step) {
  const double e = std::floor(std::log10(step));
  const double m = step / std::pow(10.0, e);
  return std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9;
}
void expectMultiples(const NiceTicks& t) {
  for (double v : t.values) {
    const double k = v / t.step;
    EXPECT_NEAR(k, std::round(k), 1e-9) << v << " step " << t.step;
  }
  for (std::size_t i = 1; i < t.values.size(); ++i) {
    EXPECT_NEAR(t.values[i] - t.values[i - 1], t.step, 1e-9 * std::max(1.0, std::abs(t.values[i])));
  }
}
}  // namespace

TEST(NiceTicks, NiceNumber) {
  EXPECT_DOUBLE_EQ(niceNumber(0.013, true), 0.01);
  EXPECT_DOUBLE_EQ(niceNumber(0.17, true), 0.2);
  EXPECT_DOUBLE_EQ(niceNumber(4.2, true), 5.0);
  EXPECT_DOUBLE_EQ(niceNumber(8.0, true), 10.0);
  EXPECT_DOUBLE_EQ(niceNumber(2.1, false), 5.0);
  EXPECT_DOUBLE_EQ(niceNumber(2.0, false), 2.0);
  EXPECT_DOUBLE_EQ(niceNumber(1234.0, false), 2000.0);
  EXPECT_DOUBLE_EQ(niceNumber(0.0, true), 1.0);
  EXPECT_DOUBLE_EQ(niceNumber(std::numeric_limits<double>::quiet_NaN(), true), 1.0);
}

TEST(NiceTicks, KnownRanges) {
  {
    const NiceTicks t = niceTicks(0.013, 0.987, 6);
    EXPECT_DOUBLE_EQ(t.lo, 0.0);
    EXPECT_DOUBLE_EQ(t.hi, 1.0);
    EXPECT_DOUBLE_EQ(t.step, 0.2);
    ASSERT_EQ(t.values.size(), 6u);
    EXPECT_EQ(t.format(t.values[3]), "0.6");  // no 0.6000000000000001
    EXPECT_EQ(t.decimals, 1);
  }
  {
    const NiceTicks t = niceTicks(-3.7, 12.2, 6);
    EXPECT_DOUBLE_EQ(t.step, 5.0);
    EXPECT_DOUBLE_EQ(t.lo, -5.0);
    EXPECT_DOUBLE_EQ(t.hi, 15.0);
    EXPECT_EQ(t.format(-5.0), "\u22125");
    EXPECT_EQ(t.format(0.0), "0");
  }
  {
    const NiceTicks t = niceTicks(7560.0, 7571.0, 6);
    EXPECT_DOUBLE_EQ(t.step, 2.0);
    EXPECT_DOUBLE_EQ(t.lo, 7560.0);
    EXPECT_DOUBLE_EQ(t.hi, 7572.0);
  }
  {
    const NiceTicks t = niceTicks(0.00012, 0.00049, 5);
    EXPECT_DOUBLE_EQ(t.step, 0.0001);
    EXPECT_EQ(t.decimals, 4);
    EXPECT_EQ(t.format(0.0003), "0.0003");
  }
  {
    // Reversed bounds are swapped.
    const NiceTicks t = niceTicks(10.0, 0.0, 6);
    EXPECT_DOUBLE_EQ(t.lo, 0.0);
    EXPECT_DOUBLE_EQ(t.hi, 10.0);
    EXPECT_DOUBLE_EQ(t.step, 2.0);
  }
}

TEST(NiceTicks, WithinFixedRange) {
  const NiceTicks t = niceTicksWithin(-0.5, 2447.5, 6);
  EXPECT_DOUBLE_EQ(t.lo, -0.5);
  EXPECT_DOUBLE_EQ(t.hi, 2447.5);
  EXPECT_DOUBLE_EQ(t.step, 500.0);
  ASSERT_EQ(t.values.size(), 5u);
  EXPECT_DOUBLE_EQ(t.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.values.back(), 2000.0);
  // A narrow fixed range still gets at least target/2 ticks.
  const NiceTicks n = niceTicksWithin(0.95, 1.62, 6);
  EXPECT_GE(n.values.size(), 3u);
  for (double v : n.values) {
    EXPECT_GE(v, 0.95);
    EXPECT_LE(v, 1.62);
  }
}

TEST(NiceTicks, RandomRangesAreNiceAndEnclosing) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> expo(-8.0, 8.0), unit(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, expo(rng));
    const double a = unit(rng) * scale, b = a + std::abs(unit(rng)) * scale + 1e-300;
    const int target = 2 + trial % 9;
    SCOPED_TRACE(::testing::Message() << "[" << a << ", " << b << "] target " << target);
    const NiceTicks t = niceTicks(a, b, target);
    EXPECT_TRUE(isNiceStep(t.step)) << t.step;
    EXPECT_LE(t.lo, a + 1e-9 * scale);
    EXPECT_GE(t.hi, b - 1e-9 * scale);
    EXPECT_GE(t.values.size(), 2u);
    EXPECT_LE(t.values.size(), static_cast<std::size_t>(3 * target + 2));
    expectMultiples(t);
    const NiceTicks w = niceTicksWithin(a, b, target);
    EXPECT_TRUE(isNiceStep(w.step));
    for (double v : w.values) {
      EXPECT_GE(v, a - 1e-9 * scale);
      EXPECT_LE(v, b + 1e-9 * scale);
    }
    expectMultiples(w);
  }
}

TEST(NiceTicks, DegenerateRanges) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (auto [a, b] : std::vector<std::pair<double, double>>{
           {5, 5}, {0, 0}, {nan, nan}, {nan, 3}, {-inf, inf}, {1e-300, 1e-300}, {-2, -2}}) {
    SCOPED_TRACE(::testing::Message() << a << ", " << b);
    const NiceTicks t = niceTicks(a, b);
    EXPECT_TRUE(std::isfinite(t.lo) && std::isfinite(t.hi));
    EXPECT_LT(t.lo, t.hi);
    EXPECT_GE(t.values.size(), 2u);
    if (std::isfinite(a) && std::isfinite(b)) {
      EXPECT_LE(t.lo, a);
      EXPECT_GE(t.hi, b);
    }
  }
}
