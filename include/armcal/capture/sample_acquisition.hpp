// armcal/capture/sample_acquisition.hpp — taking one sample: joints, frames, joints again, checks.
//
// Both capture modes take a sample the same way once the arm is at rest:
//   1. read the joints ("before");
//   2. grab `frames` fresh frames — a software-triggered camera exposes each on request; from a
//      free-running camera `flush_frames` frames that may have been exposed before step 1 are
//      dropped first — and keep the sharpest (sharpness.hpp);
//   3. read the joints again ("after"): if any joint moved more than `exposure_tolerance_rad`, the
//      frames may not show the arm at the readings, and the sample is rejected;
//   4. detect the map on the chosen frame and require `view.min_markers` markers fully in view with
//      `view.margin_px` (sample_checks.hpp).
// The result carries everything the dataset needs (the chosen frame, its device timestamp, the
// readings and their times) and, when rejected, why.
//
//   armcal::AcquiredSample s = armcal::acquireSample(joints, camera_source, camera, map, {});
//   if (s.ok) dataset.append(s.toDatasetSample("s007"), s.frame.image);
#pragma once

#include <string>
#include <vector>

#include "armcal/calibration/dataset.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/capture/sample_checks.hpp"
#include "armcal/devices/frame_source.hpp"
#include "armcal/devices/joint_source.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// How a sample is taken (defaults in brackets).
struct SampleOptions {
  int frames = 3;  ///< Frames grabbed; the sharpest is kept [3].
  /// Frames dropped before the ones grabbed from a free-running camera, whose buffers may hold
  /// frames exposed before the "before" reading [2]. A software-triggered source
  /// (FrameSource::softwareTriggered(), `trigger=software`) exposes each frame on request: none dropped.
  int flush_frames = 2;
  double exposure_tolerance_rad = 0.15 * 3.14159265358979323846 / 180;  ///< Joints before vs after [0.15°].
  MapViewCriteria view;            ///< Map markers fully in view [3, 10 px margin].
  MarkerDetectorOptions detector;  ///< Detector settings.
  int max_dropped = 25;            ///< Dropped frames in a row that make the camera "lost" [25].
  /// Throws InputError naming the option for frames < 1, flush_frames < 0, a negative tolerance.
  void validate() const;
};

/// One attempt at a sample.
struct AcquiredSample {
  bool ok = false;       ///< All checks passed.
  std::string reason;    ///< Why it was rejected, or a summary when ok.
  JointReading before;   ///< Joints read before the frames.
  JointReading after;    ///< ... and after.
  Frame frame;           ///< The sharpest frame.
  double sharpness = 0;  ///< Its imageSharpness().
  MapViewCheck view;     ///< Map-in-view check of that frame.
  /// The dataset sample: q = the "before" reading, the frame's device timestamp, the reading times.
  DatasetSample toDatasetSample(const std::string& name, bool held_out = false) const;
};

/// Takes one sample (see the header comment). Throws DeviceError when the joint source fails or the
/// camera delivers no frame (`max_dropped` drops in a row, end of stream, disconnected), InputError
/// when a frame's size differs from the camera's.
AcquiredSample acquireSample(JointSource& joints, FrameSource& source, const CameraModel& camera, const MarkerMap& map,
                             const SampleOptions& options);

/// Grabs `count` frames fresh from `source` (see step 2). Throws like acquireSample.
std::vector<Frame> grabFreshFrames(FrameSource& source, int count, const SampleOptions& options);

}  // namespace armcal
