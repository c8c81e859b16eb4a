// armcal/capture/planned_capture.hpp — drive the arm through a pose list and capture each pose.
//
// The planned capture of `armcal capture --poses plan.csv --move`: for each pose of the list (the
// `armcal plan-poses` CSV, docs/formats/dataset.md) not yet in the dataset,
//   1. send the goal to the servos at `speed_rad_s` (JointDriver::moveTo; torque is switched on
//      before the first move);
//   2. wait until the arm has settled (settle_detector.hpp: readings still within the tolerance for
//      the set time, no moving flag; DeviceError after the timeout);
//   3. check the arm reached the goal within `goal_tolerance_rad` (a blocked or overloaded joint
//      does not: the pose is rejected, the capture goes on);
//   4. take the sample (sample_acquisition.hpp), `attempts` times at most;
//   5. append it to the dataset (capture_dataset.hpp: image, then dataset.yaml, atomically).
// A pose already in the dataset (same name) is skipped, so re-running on an interrupted capture
// resumes where it stopped. `stop()` returning true (Ctrl-C) ends the loop between steps; the
// samples written are kept. Nothing here prints: every pose's outcome goes to the callback.
//
//   armcal::PlannedCaptureOptions o;  o.speed_rad_s = 0.3;
//   auto summary = armcal::runPlannedCapture(arm, camera_source, dataset, poses, o,
//       [](const armcal::PoseReport& r) { std::cerr << r.name << ": " << r.reason << "\n"; });
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "armcal/capture/capture_dataset.hpp"
#include "armcal/capture/sample_acquisition.hpp"
#include "armcal/capture/settle_detector.hpp"

namespace armcal {

/// One pose of the list.
struct CapturePose {
  std::string name;       ///< Sample name (from the CSV), e.g. "s007".
  Eigen::VectorXd q;      ///< Goal, radians, model convention.
  bool held_out = false;  ///< Written with role held_out (validation only).
};

/// Options of runPlannedCapture (defaults in brackets).
struct PlannedCaptureOptions {
  double speed_rad_s = 0.3;                                        ///< Joint speed of the moves [0.3 rad/s ≈ 17°/s].
  double goal_tolerance_rad = 1.5 * 3.14159265358979323846 / 180;  ///< Settled reading vs goal [1.5°].
  SettleOptions settle;                                            ///< When the arm counts as at rest.
  SampleOptions sample;                                            ///< How each sample is taken.
  int attempts = 2;                                                ///< Tries per pose when a sample is rejected [2].
  double poll_s = 0.02;                                            ///< Pause between joint reads while waiting [20 ms].
  /// Throws InputError naming the option for a non-positive speed, negative tolerances, attempts < 1.
  void validate() const;
};

/// What happened at one pose.
enum class PoseOutcome {
  kCaptured,     ///< Sample written.
  kAlreadyDone,  ///< The dataset already had it (resume).
  kRejected,     ///< Checks failed on every attempt, or the goal was not reached.
};

/// Report of one pose, for the terminal.
struct PoseReport {
  std::size_t index = 0;  ///< 0-based position in the pose list.
  std::size_t total = 0;  ///< Poses in the list.
  std::string name;       ///< Sample name.
  PoseOutcome outcome = PoseOutcome::kRejected;
  std::string reason;    ///< Why rejected / a summary.
  int markers = 0;       ///< Map markers fully in view (last attempt).
  double sharpness = 0;  ///< Sharpness of the chosen frame.
  double settle_s = 0;   ///< Time from the move to settled, seconds.
};

/// Totals of a planned capture.
struct PlannedCaptureSummary {
  std::size_t captured = 0, already_done = 0, rejected = 0;  ///< Poses per outcome.
  bool stopped = false;                                      ///< stop() ended it early.
  std::vector<PoseReport> reports;                           ///< Every pose visited.
};

/// Runs the planned capture (see the header comment). Throws InputError for a pose of the wrong
/// size, DeviceError for a device fault or a settle timeout (naming the pose); samples written so
/// far stay in the dataset.
PlannedCaptureSummary runPlannedCapture(JointDriver& arm, FrameSource& source, CaptureDataset& dataset,
                                        const std::vector<CapturePose>& poses, const PlannedCaptureOptions& options,
                                        const std::function<void(const PoseReport&)>& report = {},
                                        const std::function<bool()>& stop = {});

/// Waits until `joints` has settled (polling every `poll_s`); returns the last reading. Throws
/// DeviceError "<what>: <SettleDetector::describe()>" on timeout.
JointReading waitUntilSettled(JointSource& joints, const SettleOptions& settle, double poll_s, const std::string& what,
                              const std::function<bool()>& stop = {});

/// The poses of a plan CSV (`sample,image,q1..qn`, values in `units`), with the poses of
/// `held_out_csv` (may be empty) appended as held-out. Throws InputError naming the file and line
/// for a malformed CSV, a duplicate name or a pose of the wrong size (`joints` values expected).
std::vector<CapturePose> loadCapturePoses(const std::filesystem::path& csv, const std::filesystem::path& held_out_csv,
                                          const std::string& units, std::size_t joints);

}  // namespace armcal
