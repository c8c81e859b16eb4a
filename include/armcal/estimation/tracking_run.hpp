// armcal/estimation/tracking_run.hpp — the tracking loop: frames from a source through a tracker.
//
// runTracking reads a FrameSource until it ends, is disconnected, or the caller asks to stop, and
// hands every processed frame to `on_frame` *as soon as it is done* — so whatever the caller writes
// there (a CSV line, an overlay frame) is kept when the run stops for any reason. Unreadable frames
// and frames of another size (in an image folder) are counted as dropped and reported through
// `on_skipped`; a video or camera delivering frames of another size than the camera calibration is
// refused (InputError naming both sizes) before anything is processed. The loop never throws for a
// frame the tracker cannot explain (see TrackedFrame::estimate.status).
//
//   armcal::TrackingOutcome out = armcal::runTracking(*source, tracker,
//       [&](const armcal::Frame& f, const armcal::TrackedFrame& t) { csv.writeLine(row(t)); },
//       [&] { return armcal::cli::interrupted(); });
//   if (out.stop == armcal::TrackingStop::kDisconnected) std::cerr << out.message;
#pragma once

#include <functional>
#include <string>

#include "armcal/core/progress.hpp"
#include "armcal/devices/frame_source.hpp"
#include "armcal/estimation/arm_tracker.hpp"

namespace armcal {

/// Why a tracking run stopped.
enum class TrackingStop {
  kEndOfStream,   ///< The folder or video is exhausted.
  kDisconnected,  ///< The camera stopped delivering frames.
  kRequested,     ///< `stop_requested` returned true (e.g. Ctrl-C).
  kMaxFrames,     ///< `max_frames` frames were processed.
};

/// "end of stream", "disconnected", "interrupted", "frame limit".
std::string toString(TrackingStop stop);

/// How a run ended.
struct TrackingOutcome {
  TrackingStop stop = TrackingStop::kEndOfStream;  ///< Why it stopped.
  std::string message;        ///< The source's explanation (disconnect, truncated video), or empty.
  std::size_t processed = 0;  ///< Frames handed to on_frame.
};

/// Runs the loop described in the header comment. `on_skipped(frame, reason)` (may be empty) is
/// called for dropped frames; `stop_requested` (may be empty) is polled before every frame;
/// `max_frames` ≤ 0 means no limit. The source's frames must match tracker.setup().camera.
/// `reading_of` (may be empty) gives the joint reading taken with a frame (n values, or empty when
/// none); it is the tracker's IK reference until a frame succeeds (ArmTracker::process), so the
/// first frame picks the IK solution nearest to the arm's actual configuration. `progress` (may be
/// empty) is called after every frame read, processed or dropped, with (frames read,
/// source.frameCount(), frame name) when the source knows its length (an image folder, a video),
/// never for a live camera.
TrackingOutcome runTracking(FrameSource& source, ArmTracker& tracker,
                            const std::function<void(const Frame&, const TrackedFrame&)>& on_frame,
                            const std::function<bool()>& stop_requested = {},
                            const std::function<void(const Frame&, const std::string&)>& on_skipped = {},
                            long max_frames = 0, const std::string& camera_what = "camera",
                            const std::function<Eigen::VectorXd(const Frame&)>& reading_of = {},
                            const ProgressCallback& progress = {});

}  // namespace armcal
