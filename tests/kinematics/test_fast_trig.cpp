// The FK/IK fast sin/cos against the standard library.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../src/kinematics/fast_trig.hpp"

TEST(FastTrig, MatchesStdToOneUlpOverJointRanges) {
  std::mt19937_64 rng(3);
  double worst = 0;
  for (double span : {1e-6, 1.0, 3.5, 7.0, 100.0, 9.9e4}) {
    std::uniform_real_distribution<double> u(-span, span);
    for (int k = 0; k < 200000; ++k) {
      const double x = u(rng);
      double s, c;
      armcal::detail::fastSinCos(x, &s, &c);
      worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    }
  }
  EXPECT_LT(worst, 4.5e-16);
  // Edge cases: multiples of π/4 and π/2, zero, signed zero, huge and non-finite values.
  for (double x : {0.0, -0.0, M_PI / 4, M_PI / 2, M_PI, -M_PI, 3 * M_PI / 2, 2 * M_PI, 1e6, -1e12}) {
    double s, c;
    armcal::detail::fastSinCos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), 4.5e-16) << x;
    EXPECT_NEAR(c, std::cos(x), 4.5e-16) << x;
  }
  double s, c;
  armcal::detail::fastSinCos(NAN, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}
