// armcal/report/estimate_report.hpp — joint estimates as tables (text, CSV) and JSON.
//
// Every estimate — one image of `armcal estimate`, one frame of `armcal track` — becomes one
// EstimateRecord; a list of them renders as
//   * an armcal::Table (estimatesTable): one row per image/frame with the status, the chosen joint
//     angles, their standard deviations, the fit and, when the joint readings (or the simulation's
//     truth) are known, the difference per joint. Angles in radians or, with AngleUnit::kDeg,
//     degrees (the unit is in every header: "q1 [deg]"). Its CSV is the CSV output;
//   * a JSON document (estimatesJson, format armcal.estimates, version 1) with everything: every IK
//     solution with its residuals, the chosen one, the joint covariance, the map pose;
//   * a per-joint summary (estimateSummaryTable): RMS of estimate − reading and estimate − truth,
//     mean σ and the share of joints whose truth lies within 3σ.
// docs/formats/estimates.md documents the columns and fields.
//
//   std::vector<armcal::EstimateRecord> recs;
//   recs.push_back(armcal::makeEstimateRecord("img_000.png", estimate, detections.markers.size()));
//   recs.back().reading = q_reading;
//   std::cout << armcal::estimatesTable(arm, recs, armcal::AngleUnit::kDeg).toText();
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/estimation/joint_estimator.hpp"
#include "armcal/report/display_units.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// One image's or frame's estimate, ready for reporting.
struct EstimateRecord {
  std::string name;                        ///< Image file or "frame N".
  std::optional<double> timestamp_s;       ///< Frame time [s] (tracking).
  std::size_t markers = 0;                 ///< Map markers detected.
  JointEstimate estimate;                  ///< The estimate.
  std::optional<Eigen::VectorXd> reading;  ///< Joint reading [rad] (dataset), if known.
  std::optional<Eigen::VectorXd> truth;    ///< True joints [rad] (simulation), if known.
  /// Timing of the stages [s] (tracking; 0 when not measured).
  double detect_seconds = 0, pose_seconds = 0, ik_seconds = 0;
};

/// A record from an estimate (name, detected marker count).
EstimateRecord makeEstimateRecord(const std::string& name, const JointEstimate& estimate, std::size_t markers);

/// Which optional column groups a table has.
struct EstimateColumns {
  bool time = false;            ///< "t [s]".
  bool reading = false;         ///< "q_i-reading".
  bool reading_values = false;  ///< "reading_q_i": the readings themselves (live tracking with a joint source).
  bool truth = false;           ///< "q_i-truth".
  bool timing = false;          ///< "detect/pose/ik [ms]".
  /// The groups for which at least one record has data.
  static EstimateColumns of(const std::vector<EstimateRecord>& records);
};

/// The per-record table (see the header comment). Joint columns are named after the model's joints.
/// Columns: image, [t], status, markers, q_i, sigma_q_i, [reading_q_i], [q_i-reading], [q_i-truth], rms [px],
/// solutions, branch, position_residual [mm], angle_residual [deg or rad], [detect, pose, ik [ms]].
/// The optional groups are those of `columns` (default: EstimateColumns::of(records)); a fixed set
/// lets a stream of one-record tables share one CSV header.
Table estimatesTable(const RobotModel& model, const std::vector<EstimateRecord>& records, AngleUnit unit,
                     const std::optional<EstimateColumns>& columns = std::nullopt);

/// The JSON document (format armcal.estimates, version 1). `inputs` is stored as "inputs"
/// (file names the run used).
nlohmann::json estimatesJson(const RobotModel& model, const std::vector<EstimateRecord>& records,
                             const nlohmann::json& inputs);

/// Per joint over the records with status ok: count, RMS of (estimate − reading) and
/// (estimate − truth) when known, mean σ, and the share within 3σ of the truth.
Table estimateSummaryTable(const RobotModel& model, const std::vector<EstimateRecord>& records, AngleUnit unit);

/// The records' accuracy pooled over all joints (the one-line summaries of `armcal run`'s estimate
/// stage; estimateSummaryTable gives it per joint). Revolute differences wrapped into (−π, π].
struct EstimateAccuracy {
  std::size_t ok = 0;                ///< Records with status ok.
  std::size_t reading_values = 0;    ///< Joint values of ok records compared with a reading.
  double rms_vs_reading = 0;         ///< RMS of (estimate − reading) [rad; m prismatic], 0 without.
  std::size_t truth_values = 0;      ///< Joint values of ok records compared with the truth.
  double rms_vs_truth = 0;           ///< RMS of (estimate − truth), 0 without a truth.
  double rms_reading_vs_truth = 0;   ///< RMS of (reading − truth): the readings' own error, 0 without.
  double percent_within_3sigma = 0;  ///< Share of joint values with |estimate − truth| ≤ 3σ [%].
};

/// EstimateAccuracy of `records`.
EstimateAccuracy estimateAccuracy(const RobotModel& model, const std::vector<EstimateRecord>& records);

}  // namespace armcal
