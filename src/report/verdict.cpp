#include "armcal/report/verdict.hpp"

#include <cmath>
#include <cstdio>

namespace armcal {

std::string gradeName(Grade grade) {
  switch (grade) {
    case Grade::kGood:
      return "good";
    case Grade::kCheck:
      return "check";
    case Grade::kPoor:
      return "poor";
    case Grade::kNotChecked:
      break;
  }
  return "not checked";
}

Grade gradeOf(double value, const GradeThresholds& t) {
  if (!std::isfinite(value)) return Grade::kNotChecked;
  if (value < t.good_below) return Grade::kGood;
  return value >= t.poor_from ? Grade::kPoor : Grade::kCheck;
}

std::string thresholdText(const GradeThresholds& t) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "good < %g %s, poor ≥ %g %s", t.good_below, t.unit, t.poor_from, t.unit);
  return buf;
}

}  // namespace armcal
