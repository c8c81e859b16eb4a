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
//   * parameters.csv and validation.csv: the two main tables, in their documented units
//     (kIdentificationFileUnits: mm, deg, px), as are the tables inside identification.json;
//   * the console tables and summary lines (Table::toText), in the units the caller chooses
//     (`armcal identify`: metres and radians, --mm, --deg).
// docs/formats/identification.md documents the fields.
//
//   armcal::IdentificationReport rep{...};      // the results, filled by the caller
//   std::cout << armcal::identifiedParametersTable(rep, armcal::DisplayUnits{}).toText();   // m, rad
//   armcal::writeIdentificationFiles("calibrated/", rep, armcal::Overwrite::kRefuse);
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/report/display_units.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// Version of the armcal.identification format written here (2: model_covariance, weak
/// directions, targets; 3: identification.yaml round-trip exact (17 digits) and also the output of
/// the run's identify stage, which wrote hand_eye.yaml before; 4: identification.json also holds
/// the fit counts, the start RMS, the held-out reprojection and every sample's camera pose error —
/// the run's identify stage writes identification.json through this header instead of its own
/// result.json).
inline constexpr int kIdentificationFormatVersion = 4;

/// The units of parameters.csv, validation.csv and the tables inside identification.json
/// (docs/formats/identification.md): millimetres and degrees (pixels as they are).
inline constexpr DisplayUnits kIdentificationFileUnits{LengthUnit::kMm, AngleUnit::kDeg};

/// The camera pose predicted by the nominal and the calibrated model against a reference.
struct IdentificationValidation {
  bool held_out = false;                 ///< On held-out samples (else on the calibration samples).
  std::string reference;                 ///< "truth" or "vision (PnP map_T_cam)".
  PoseErrors nominal;                    ///< Nominal model + hand-eye start.
  PoseErrors calibrated;                 ///< The identified model.
  std::optional<PoseErrors> true_model;  ///< The true model (simulated datasets: the floor).
};

/// Reprojection RMS of the held-out samples at their joint readings (they include the readings'
/// error: the fit estimates the true angles of its own samples only).
struct HeldOutReprojection {
  double nominal_px = 0;     ///< Nominal model with the hand-eye start, px.
  double calibrated_px = 0;  ///< The identified model, px.
};

/// The camera pose of every compared sample (calibration and held-out, in dataset order) predicted
/// at its joint readings by the nominal model (with the hand-eye start) and by the identified one.
struct SampleErrors {
  std::vector<std::string> samples;  ///< Sample names.
  std::vector<bool> held_out;        ///< Per sample: held out of the fit.
  PoseErrors nominal_vs_vision;      ///< Against the camera pose measured by vision (PnP map_T_cam).
  PoseErrors calibrated_vs_vision;   ///< Same, identified model.
  /// Against the true camera pose of a simulated dataset, over the samples that have one.
  std::optional<PoseErrors> nominal_vs_truth, calibrated_vs_truth;
  /// With the truth: the simulation's quantisation floor (SimulationTruth::floor_mean_m), m.
  double truth_floor_mean_m = 0;
};

/// One sample that shows the map, as compareIdentification needs it.
struct ComparedSample {
  IdentificationSample sample;         ///< Name, joint readings (rad), observation.
  bool held_out = false;               ///< Held out of the fit.
  Pose map_T_cam = Pose::Identity();   ///< The camera in the map frame measured by vision, m.
  std::optional<Pose> map_T_cam_true;  ///< The true one (simulated datasets), m.
};

/// The true setup of a simulated dataset: its truth file and the true robot model it names.
struct IdentificationTrueSetup {
  SimulationTruth truth;  ///< ee_T_cam, base_T_map, the quantisation floor.
  RobotModel robot;       ///< The true robot model.
};

/// Everything one identification reports.
struct IdentificationReport {
  std::string dataset;                     ///< Absolute dataset folder.
  std::string robot_calibrated;            ///< File name of the calibrated robot model (beside the report).
  IdentificationOptions options;           ///< The options it ran with.
  HandEyeResult hand_eye;                  ///< The hand-eye starts (nominal model).
  IdentificationResult result;             ///< The fit.
  std::size_t samples_fitted = 0;          ///< Calibration samples in the fit.
  std::vector<double> truth_raw;           ///< True parameter values (simulated datasets), else empty.
  std::vector<double> truth_identifiable;  ///< The truth in the identifiable parametrisation, else empty.
  std::vector<std::pair<std::string, std::string>> skipped;  ///< (sample, reason) not used.
  CrossValidation cross_validation;                          ///< folds == 0 when not run.
  IdentificationValidation validation;                       ///< Camera pose errors.
  std::size_t samples_held_out = 0;                          ///< Held-out samples that show the map.
  std::optional<HeldOutReprojection> held_out_reprojection;  ///< With held-out samples.
  SampleErrors sample_errors;                                ///< Every sample's camera pose error.
};

/// Fills `report`'s validation (held-out samples, else the calibration ones, against the truth when
/// every one of them has a true pose, else against vision), samples_held_out,
/// held_out_reprojection and sample_errors from `problem` (the nominal model, camera and hand-eye
/// start the fit began from), report.result and `samples` (every sample that shows the map, in
/// dataset order). `armcal identify` and the run's identify stage both call it.
void compareIdentification(IdentificationReport& report, const IdentificationProblem& problem,
                           const std::vector<ComparedSample>& samples,
                           const std::optional<IdentificationTrueSetup>& truth);

/// Every OpenCV hand-eye method of `hand_eye`: its consistency RMS, the translations of its X
/// (named `x_name`: ee_T_cam, or base_T_cam eye-to-hand) and Z (`z_name`: base_T_map, or
/// ee_T_map), lengths and angles in `units`; the start and degenerate methods marked; notes with
/// the consistent methods' spread and the methods left out. Used by `identify` (handEyeTable) and
/// `handeye`.
Table handEyeMethodsTable(const HandEyeResult& hand_eye, const std::string& title, const std::string& x_name,
                          const std::string& z_name, const DisplayUnits& units);

/// "Hand-eye initialisation (AX = ZB, nominal model)": handEyeMethodsTable for ee_T_cam and
/// base_T_map in `units`, with a note on what the methods' differences mean.
Table handEyeTable(const HandEyeResult& hand_eye, const DisplayUnits& units);
/// "Skipped samples": sample, reason.
Table skippedSamplesTable(const std::vector<std::pair<std::string, std::string>>& skipped);
/// "Identified parameters": start, estimate, σ, truth and status; lengths and angles in `units`
/// (each row's unit in its "unit" column, pixels as px).
Table identifiedParametersTable(const IdentificationReport& report, const DisplayUnits& units);
/// "Weakly identifiable combinations": 3σ in target units and the direction.
Table weakCombinationsTable(const IdentificationResult& result);
/// "Camera pose error on …": nominal, calibrated (and true) model vs the reference, in `units`.
Table identificationValidationTable(const IdentificationValidation& validation, const DisplayUnits& units);
/// The fit, observability, corner-noise and joint-reading lines printed after the tables (the
/// joint reading σ in `units`), word-wrapped to kConsoleColumns.
std::string identificationSummaryText(const IdentificationReport& report, const DisplayUnits& units);
/// The cross-validation lines ("5-fold cross-validation: …", the camera position error in
/// `units`, word-wrapped to kConsoleColumns), empty when none ran.
std::string crossValidationText(const CrossValidation& cv, const DisplayUnits& units);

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
