// armcal/report/identification_report.hpp — one identification's tables, YAML and JSON.
//
// An identification (calibration/identification.hpp) is reported the same way wherever it runs —
// `armcal identify` and the `identify` stage of `armcal run` write their files through this
// header, so they are the same files:
//   * identification.yaml (format armcal.identification, version 3): the calibrated robot's file
//     name, ee_T_cam, base_T_map and the parameter covariance — what `armcal estimate --hand-eye`
//     reads (estimation/hand_eye_file.hpp);
//   * identification.json (same format and version): everything — solver, observability, the
//     hand-eye starts, every parameter with its σ (and the truth of a simulated dataset), the weak
//     combinations, the covariance, the skipped samples, the cross-validation, the validation;
//   * parameters.csv and validation.csv: the two main tables;
//   * the console tables and summary lines (Table::toText).
// docs/formats/identification.md documents the fields.
//
//   armcal::IdentificationReport rep{...};      // the results, filled by the caller
//   std::cout << armcal::identifiedParametersTable(rep).toText();
//   armcal::writeIdentificationFiles("calibrated/", rep, armcal::Overwrite::kRefuse);
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// Version of the armcal.identification format written here (2: model_covariance, weak
/// directions, targets; 3: identification.yaml round-trip exact (17 digits) and also the output of
/// the run's identify stage, which wrote hand_eye.yaml before).
inline constexpr int kIdentificationFormatVersion = 3;

/// The camera pose predicted by the nominal and the calibrated model against a reference.
struct IdentificationValidation {
  bool held_out = false;               ///< On held-out samples (else on the calibration samples).
  std::string reference;               ///< "truth" or "vision (PnP map_T_cam)".
  PoseErrors nominal;                  ///< Nominal model + hand-eye start.
  PoseErrors calibrated;               ///< The identified model.
  std::optional<PoseErrors> true_model;  ///< The true model (simulated datasets: the floor).
};

/// Everything one identification reports.
struct IdentificationReport {
  std::string dataset;            ///< Absolute dataset folder.
  std::string robot_calibrated;   ///< File name of the calibrated robot model (beside the report).
  IdentificationOptions options;  ///< The options it ran with.
  HandEyeResult hand_eye;         ///< The hand-eye starts (nominal model).
  IdentificationResult result;    ///< The fit.
  std::size_t samples_fitted = 0; ///< Calibration samples in the fit.
  std::vector<double> truth_raw;           ///< True parameter values (simulated datasets), else empty.
  std::vector<double> truth_identifiable;  ///< The truth in the identifiable parametrisation, else empty.
  std::vector<std::pair<std::string, std::string>> skipped;  ///< (sample, reason) not used.
  CrossValidation cross_validation;        ///< folds == 0 when not run.
  IdentificationValidation validation;     ///< Camera pose errors.
};

/// "Hand-eye initialisation (AX = ZB, nominal model)": every method's consistency and translations.
Table handEyeTable(const HandEyeResult& hand_eye);
/// "Skipped samples": sample, reason.
Table skippedSamplesTable(const std::vector<std::pair<std::string, std::string>>& skipped);
/// "Identified parameters": start, estimate, σ (mm, deg, px), truth and status.
Table identifiedParametersTable(const IdentificationReport& report);
/// "Weakly identifiable combinations": 3σ in target units and the direction.
Table weakCombinationsTable(const IdentificationResult& result);
/// "Camera pose error on …": nominal, calibrated (and true) model vs the reference.
Table identificationValidationTable(const IdentificationValidation& validation);
/// The fit, observability, corner-noise and joint-reading lines printed after the tables.
std::string identificationSummaryText(const IdentificationReport& report);
/// The cross-validation line ("5-fold cross-validation: …"), empty when none ran.
std::string crossValidationText(const CrossValidation& cv);

/// The hand-eye starts as JSON: per method its validity, consistency (rms_position_m,
/// rms_rotation_rad) and ee_T_cam, base_T_map (row-major 4×4) — identification.json's "hand_eye"
/// and the `fk` stage's "methods" of `armcal run`.
nlohmann::json handEyeMethodsJson(const HandEyeResult& hand_eye);
/// identification.yaml: format, robot file, ee_T_cam, base_T_map, model_covariance.
std::string identificationYaml(const IdentificationReport& report);
/// identification.json (format armcal.identification, version kIdentificationFormatVersion).
nlohmann::json identificationJson(const IdentificationReport& report);

/// Writes identification.yaml, identification.json, parameters.csv and validation.csv into `dir`
/// (the robot model and a refined camera are the caller's: their formats are their own).
void writeIdentificationFiles(const std::filesystem::path& dir, const IdentificationReport& report, Overwrite policy);
/// The names writeIdentificationFiles writes, in order.
std::vector<std::string> identificationFileNames();

}  // namespace armcal
