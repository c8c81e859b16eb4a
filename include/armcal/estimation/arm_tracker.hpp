// armcal/estimation/arm_tracker.hpp — joint angles over a sequence, with temporal continuity.
//
// ArmTracker runs the per-image estimate (joint_estimator.hpp) frame after frame and carries two
// things from one frame to the next:
//   * the previous frame's map pose seeds the detector: the map's markers are predicted where the
//     camera will see them (predictMarkerHints) and refined there, which skips the candidate search —
//     the detector verifies each hinted marker and falls back to the full search by itself when the
//     prediction is off, so a hint never loses a marker. The prediction extrapolates the joints at
//     constant velocity from the last two estimated frames, q̂ = q₁ + (q₁ − q₀)·(t − t₁)/(t₁ − t₀),
//     and moves the last observed map pose by the motion of the arm model from q₁ to q̂:
//     cam_T_map ≈ cam_T_map(q̂) · cam_T_map(q₁)⁻¹ · cam_T_map₁ (a single good frame: its own pose);
//   * the previous frame's joint angles are the reference of the IK choice, so the tracker stays on
//     one branch (elbow up/down, shoulder front/back) instead of jumping between equivalent ones.
// A frame without the map, or with a pose the arm cannot take, is reported (its status) and counted;
// the hints are dropped and tracking resumes from the full search on the next frame, still preferring
// the last good joint angles. The time of each stage — detection, map pose, IK + refinement — is
// measured per frame.
//
//   armcal::ArmTracker tracker(setup);
//   armcal::TrackedFrame t = tracker.process(gray, timestamp_s);
//   if (t.estimate.status == armcal::EstimateStatus::kOk) log(t.timestamp_s, t.estimate.q);
//   tracker.counters().map_missing;   // frames without the map so far
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <optional>

#include "armcal/estimation/joint_estimator.hpp"
#include "armcal/markers/marker_detector.hpp"

namespace armcal {

/// Parameters of ArmTracker (defaults in brackets).
struct TrackerOptions {
  MarkerDetectorOptions detector;   ///< Marker detection.
  JointEstimatorOptions estimator;  ///< Per-frame estimate.
  bool use_hints = true;            ///< Seed detection with the previous frame's pose [true].
};

/// One processed frame.
struct TrackedFrame {
  std::size_t index = 0;        ///< Frame index (as given to process()).
  double timestamp_s = 0;       ///< Frame time [s].
  MarkerDetections detections;  ///< The detected map markers.
  JointEstimate estimate;       ///< The estimate (status says whether it is usable).
  bool hinted = false;          ///< Detection was seeded by the previous pose and the hints held.
  double detect_seconds = 0;    ///< Wall time of detection [s].
  double pose_seconds = 0;      ///< Wall time of the map pose [s].
  double ik_seconds = 0;        ///< Wall time of IK, refinement and covariance [s].
  double total_seconds = 0;     ///< Wall time of process() [s].
  /// CPU time of the calling thread in process() [s]: equals total_seconds on an idle core, and
  /// stays the one-core cost when other processes compete for the CPU.
  double cpu_seconds = 0;
};

/// Frame counts of a tracking run.
struct TrackerCounters {
  std::size_t frames = 0;       ///< Frames processed (excluding dropped ones).
  std::size_t estimated = 0;    ///< Frames with status kOk.
  std::size_t map_missing = 0;  ///< Frames without the map.
  std::size_t unreachable = 0;  ///< Frames whose camera pose the arm cannot take.
  std::size_t failed = 0;       ///< Frames whose estimate did not converge.
  std::size_t singular = 0;     ///< Frames at a singular configuration (status kSingular).
  std::size_t dropped = 0;      ///< Frames the source could not deliver (countDropped()).
  std::size_t hinted = 0;       ///< Frames whose detection used the previous pose.
};

/// Estimates the arm's joints frame by frame (see the header comment). Not thread-safe.
class ArmTracker {
 public:
  /// Validates `setup` (InputError naming what is wrong) and the options.
  explicit ArmTracker(CameraOnArm setup, TrackerOptions options = {});

  /// Processes one 8-bit frame of the camera's size (InputError otherwise, naming both sizes).
  /// `q_reading` (optional joint reading, n values) is the IK reference until a frame succeeds.
  TrackedFrame process(const cv::Mat& image, std::size_t index, double timestamp_s,
                       const Eigen::VectorXd& q_reading = Eigen::VectorXd());

  /// Counts a frame the source failed to deliver.
  void countDropped() { ++counters_.dropped; }
  /// Counts so far.
  const TrackerCounters& counters() const { return counters_; }
  /// The setup.
  const CameraOnArm& setup() const { return setup_; }
  /// The last successful joint estimate (empty before the first).
  const Eigen::VectorXd& lastJoints() const { return last_q_; }
  /// Forgets the previous frame (hints and reference).
  void reset();

 private:
  CameraOnArm setup_;
  TrackerOptions options_;
  TrackerCounters counters_;
  std::optional<Pose> last_cam_T_map_;
  Eigen::VectorXd last_q_;
  double last_t_ = 0;
  Eigen::VectorXd prev_q_;  // the good frame before the last one, for the velocity
  double prev_t_ = 0;
  /// The predicted cam_T_map at time t (see the header comment), if there is a last pose.
  std::optional<Pose> predictCamTMap(double t) const;
};

}  // namespace armcal
