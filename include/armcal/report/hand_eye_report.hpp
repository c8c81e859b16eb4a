// armcal/report/hand_eye_report.hpp — the result of `armcal handeye` (hand-eye from robot poses):
// one struct, its files and its console tables.
//
// `armcal handeye DATASET -o OUT` writes, through writeHandEyeFiles:
//
//   OUT/hand_eye.yaml   format armcal.pose_hand_eye v1 (docs/formats/hand_eye.md): the setup, the two
//                       transforms (eye-in-hand: ee_T_cam and base_T_map, which `armcal estimate
//                       --hand-eye` and loadHandEye read; eye-to-hand: base_T_cam and ee_T_map), their
//                       σ and 12×12 covariance. "ee" is the frame whose pose the robot reports (tool).
//   OUT/hand_eye.json   format armcal.pose_hand_eye_report v2: the same plus OpenCV's methods, the
//                       noise model, per-sample figures, held-out validation, suspect samples and,
//                       for simulated datasets, the errors against the truth.
//   OUT/samples.csv     the per-sample table.
//
//   armcal::HandEyeReport rep;  rep.result = armcal::solvePoseHandEye(samples, camera, options);
//   std::cout << armcal::handEyeResultTable(rep, armcal::DisplayUnits{}).toText();   // m, rad
//   armcal::writeHandEyeFiles("out", rep, armcal::Overwrite::kRefuse);
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "armcal/calibration/pose_hand_eye.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/report/display_units.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// The true transforms of a simulated study (X and Z in the setup's meaning).
struct HandEyeTruth {
  Pose X = Pose::Identity();  ///< True tool_T_cam (eye-in-hand) or base_T_cam (eye-to-hand).
  Pose Z = Pose::Identity();  ///< True base_T_target or tool_T_target.
};

/// Everything `armcal handeye` reports.
struct HandEyeReport {
  std::string dataset;         ///< Dataset folder, absolute.
  std::string target;          ///< What the images show: "map 'NAME'" or the board (CalibrationPattern::describe).
  PoseHandEyeOptions options;  ///< The noise model used.
  PoseHandEyeResult result;    ///< The solution.
  std::vector<std::pair<std::string, std::string>> skipped;  ///< (sample, reason) not used.
  std::optional<HandEyeTruth> truth;                         ///< Simulated datasets.
};

/// File names of X and Z for a setup: {"ee_T_cam", "base_T_map"} or {"base_T_cam", "ee_T_map"}.
std::pair<std::string, std::string> handEyeTransformNames(HandEyeSetup setup);

/// OpenCV's methods as a start (consistency RMS and translations of X and Z), in `units`.
Table handEyeStartTable(const HandEyeReport& report, const DisplayUnits& units);
/// The refined X and Z with σ (the truth errors are in handEyeSummaryText), in `units`.
Table handEyeResultTable(const HandEyeReport& report, const DisplayUnits& units);
/// Per-sample figures (fitted, then held-out) in mm and deg, the units of samples.csv; the console
/// shows it through tableInUnits (report/table_units.hpp).
Table handEyeSamplesTable(const HandEyeReport& report);
/// A few lines: fit RMS, χ², held-out figures, the truth errors when known, suspects; lengths and
/// angles in `units`, named.
std::string handEyeSummaryText(const HandEyeReport& report, const DisplayUnits& units);

/// OUT/hand_eye.yaml's text (armcal.pose_hand_eye v1).
std::string handEyeYaml(const HandEyeReport& report);
/// OUT/hand_eye.json's document (armcal.pose_hand_eye_report v2).
nlohmann::json handEyeJson(const HandEyeReport& report);
/// Writes hand_eye.yaml, hand_eye.json and samples.csv into `dir`, each atomically.
void writeHandEyeFiles(const std::filesystem::path& dir, const HandEyeReport& report, Overwrite policy);
/// The names writeHandEyeFiles writes.
std::vector<std::string> handEyeFileNames();

}  // namespace armcal
