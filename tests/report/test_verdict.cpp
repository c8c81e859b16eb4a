// The report's verdict grades: boundaries as documented (good below the first threshold, poor from
// the second on), non-finite numbers not graded, and the threshold text the report prints.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "armcal/report/verdict.hpp"

namespace armcal {
namespace {

TEST(Verdict, GradesAtTheDocumentedBoundaries) {
  const GradeThresholds t{0.5, 1.0, "px"};
  EXPECT_EQ(gradeOf(0.0, t), Grade::kGood);
  EXPECT_EQ(gradeOf(std::nextafter(0.5, 0.0), t), Grade::kGood);
  EXPECT_EQ(gradeOf(0.5, t), Grade::kCheck);
  EXPECT_EQ(gradeOf(std::nextafter(1.0, 0.0), t), Grade::kCheck);
  EXPECT_EQ(gradeOf(1.0, t), Grade::kPoor);
  EXPECT_EQ(gradeOf(1e9, t), Grade::kPoor);
  EXPECT_EQ(gradeOf(std::nan(""), t), Grade::kNotChecked);
  EXPECT_EQ(gradeOf(std::numeric_limits<double>::infinity(), t), Grade::kNotChecked);
  EXPECT_EQ(gradeName(Grade::kCheck), "check");
  EXPECT_EQ(gradeName(Grade::kNotChecked), "not checked");
}

TEST(Verdict, ThresholdsAreOrderedAndPrintedWithTheirUnits) {
  for (const GradeThresholds& t : {kCameraRmsPx, kMapDistancePercent, kKinematicsPositionMm, kJointsVsReadingDeg}) {
    EXPECT_LT(t.good_below, t.poor_from) << t.unit;
  }
  EXPECT_EQ(thresholdText(kCameraRmsPx), "good < 0.5 px, poor ≥ 1 px");
  EXPECT_EQ(thresholdText(kJointsVsReadingDeg), "good < 0.25 deg, poor ≥ 1 deg");
  // The paper's own camera RMS (0.38 px) is good; its map distance errors (1.64–1.81 %) are "check".
  EXPECT_EQ(gradeOf(0.38, kCameraRmsPx), Grade::kGood);
  EXPECT_EQ(gradeOf(1.81, kMapDistancePercent), Grade::kCheck);
}

}  // namespace
}  // namespace armcal
