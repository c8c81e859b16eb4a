// armcal/capture/manual_capture.hpp — the user poses the arm, armcal takes the samples.
//
// The manual capture of `armcal capture` without a pose list: the arm is posed by hand (torque
// off) or by its own controller, and armcal only watches. Every loop it reads the joints, grabs a
// frame and reports a status (map markers seen, sharpness, still-for, samples so far and the
// joint-range coverage, joint_coverage.hpp) to the callback, which draws the terminal's live line.
// A sample is taken (sample_acquisition.hpp: joints before/after, sharpest frame, map in view)
//   * when `sample_requested()` returns true (a key press), or
//   * with `auto_still_s` > 0, when the readings have been still that long (settle_detector.hpp)
//     and differ from the previous sample's by more than `min_change_rad` on some joint, so one
//     pose is taken once.
// It ends after `count` samples (0: no limit) or when `stop()` returns true; samples are
// written as they are taken (capture_dataset.hpp), named s000, s001, … after those already there.
//
//   armcal::ManualCaptureOptions o;  o.auto_still_s = 1.0;  o.count = 40;
//   armcal::runManualCapture(joints, camera_source, dataset, o, draw_status, key_pressed, ctrl_c);
#pragma once

#include <functional>
#include <string>

#include "armcal/capture/capture_dataset.hpp"
#include "armcal/capture/sample_acquisition.hpp"
#include "armcal/capture/settle_detector.hpp"

namespace armcal {

/// Options of runManualCapture (defaults in brackets).
struct ManualCaptureOptions {
  double auto_still_s = 0;  ///< Sample automatically when still this long, s [0: on request only].
  double min_change_rad = 2.0 * 3.14159265358979323846 / 180;  ///< Auto: move this much between samples [2°].
  SettleOptions settle = [] {
    SettleOptions s;
    s.timeout_s = 0;
    return s;
  }();                     ///< Stillness (no timeout).
  SampleOptions sample;    ///< How each sample is taken.
  int count = 0;           ///< Stop after this many new samples [0: no limit].
  int coverage_bins = 10;  ///< Bins per joint range for the coverage figure [10].
  bool held_out = false;   ///< Write the samples as held-out (validation) samples.
  /// Throws InputError naming the option for negative times or changes, count < 0.
  void validate() const;
};

/// What the status line shows.
struct ManualCaptureStatus {
  int markers_seen = 0;     ///< Map markers detected in the current frame.
  int markers_in_view = 0;  ///< ... fully in view with the margin.
  double sharpness = 0;     ///< Sharpness of the current frame.
  double still_s = 0;       ///< How long the readings have been still, s.
  std::size_t samples = 0;  ///< Samples in the dataset.
  std::string coverage;     ///< Joint-range coverage, "q1 40% q2 30% …".
  std::string last_event;   ///< "s004 captured (5 markers)" / "rejected: …" / "".
};

/// Totals of a manual capture.
struct ManualCaptureSummary {
  std::size_t captured = 0, rejected = 0;  ///< Samples taken / attempts rejected.
};

/// Runs the manual capture (see the header comment). Throws DeviceError for device faults,
/// InputError for frames of the wrong size; samples written so far stay in the dataset.
ManualCaptureSummary runManualCapture(JointSource& joints, FrameSource& source, CaptureDataset& dataset,
                                      const ManualCaptureOptions& options,
                                      const std::function<void(const ManualCaptureStatus&)>& status,
                                      const std::function<bool()>& sample_requested, const std::function<bool()>& stop);

/// The first name s000, s001, … not yet used in `dataset`.
std::string nextSampleName(const CaptureDataset& dataset);

}  // namespace armcal
