// armcal/report/verdict.hpp — the report's headline: good / check / poor for each part of a run.
//
// A user should learn from the first lines of a report whether the calibration can be used. Each
// part gets one number and a grade against two thresholds (good below the first, poor from the
// second on, "check" between), and the report prints the number with both thresholds, so the
// grade can be argued with:
//
//   part        number                                              good      poor from
//   camera      RMS reprojection error of the calibration [px]      < 0.5     1.0
//   map         worst Table-3 distance error [%]                     < 1       3
//   kinematics  mean |camera position model − vision| [mm]          < 1       3
//   joints      RMS |estimate − reading| over the joints [deg]      < 0.25    1.0
//
// Where the thresholds come from: the paper's camera calibration reaches 0.38 px and OpenCV's
// sample photos 0.2–0.4 px; above 1 px the corners or the lens model are wrong. The paper's map
// distances are off by 1.64–1.81 % (its print scale), armcal's detector on clean prints < 0.1 %;
// 3 % is a wrongly scaled print. The Reactor's AX-12 servos read in 0.29° steps, which alone move
// the camera by ~0.4 mm at the paper's reach (the quantisation floor), so 1 mm is ~2× the floor and
// 3 mm is what an unidentified nominal model gives (4.5 mm on the demo). The joint estimate differs
// from an AX-12 reading by the reading's own 0.084° RMS quantisation plus the estimate's σ
// (0.03–0.15°); 1° is a wrong model or a mis-read joint.
//
//   armcal::Grade g = armcal::gradeOf(0.31, armcal::kCameraRmsPx);   // kGood
//   std::string s = armcal::thresholdText(armcal::kCameraRmsPx);      // "good < 0.5 px, poor ≥ 1 px"
#pragma once

#include <string>

namespace armcal {

/// A part's grade.
enum class Grade {
  kGood,        ///< Below the good threshold: use it.
  kCheck,       ///< Between the thresholds: usable, but look at the section.
  kPoor,        ///< At or above the poor threshold: do not use it before fixing the cause.
  kNotChecked,  ///< No number to grade (e.g. a camera taken from a file without its RMS).
};

/// "good", "check", "poor", "not checked".
std::string gradeName(Grade grade);

/// Thresholds of one graded number (smaller is better): good below `good_below`, poor from
/// `poor_from` on (good_below ≤ poor_from), in `unit`.
struct GradeThresholds {
  double good_below;  ///< Upper bound (exclusive) of "good".
  double poor_from;   ///< Lower bound (inclusive) of "poor".
  const char* unit;   ///< Unit of the number, e.g. "px", "%", "mm", "deg".
};

/// Camera calibration: RMS reprojection error [px].
inline constexpr GradeThresholds kCameraRmsPx{0.5, 1.0, "px"};
/// Map: the worst of the horizontal and vertical Table-3 distance errors [%].
inline constexpr GradeThresholds kMapDistancePercent{1.0, 3.0, "%"};
/// Kinematics: mean distance between the camera position of the calibrated model and vision's [mm].
inline constexpr GradeThresholds kKinematicsPositionMm{1.0, 3.0, "mm"};
/// Joints: RMS of estimate − reading over every joint of every estimated image [deg].
inline constexpr GradeThresholds kJointsVsReadingDeg{0.25, 1.0, "deg"};

/// The grade of `value` (kNotChecked for a value that is not finite).
Grade gradeOf(double value, const GradeThresholds& t);

/// "good < 0.5 px, poor ≥ 1 px".
std::string thresholdText(const GradeThresholds& t);

}  // namespace armcal
