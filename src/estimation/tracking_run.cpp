#include "armcal/estimation/tracking_run.hpp"

#include <algorithm>

namespace armcal {

std::string toString(TrackingStop stop) {
  switch (stop) {
    case TrackingStop::kEndOfStream:
      return "end of stream";
    case TrackingStop::kDisconnected:
      return "disconnected";
    case TrackingStop::kRequested:
      return "interrupted";
    case TrackingStop::kMaxFrames:
      return "frame limit";
  }
  return "unknown";
}

TrackingOutcome runTracking(FrameSource& source, ArmTracker& tracker,
                            const std::function<void(const Frame&, const TrackedFrame&)>& on_frame,
                            const std::function<bool()>& stop_requested,
                            const std::function<void(const Frame&, const std::string&)>& on_skipped, long max_frames,
                            const std::string& camera_what,
                            const std::function<Eigen::VectorXd(const Frame&)>& reading_of,
                            const ProgressCallback& progress) {
  const CameraModel& cam = tracker.setup().camera;
  source.requireSize(cam.width, cam.height, camera_what);
  TrackingOutcome out;
  Frame frame;
  const std::size_t total = source.frameCount();
  std::size_t read = 0;
  const auto advance = [&] {
    ++read;
    if (progress && total > 0) progress(std::min(read, total), total, frame.name);
  };
  for (;;) {
    if (stop_requested && stop_requested()) {
      out.stop = TrackingStop::kRequested;
      break;
    }
    if (max_frames > 0 && static_cast<long>(out.processed) >= max_frames) {
      out.stop = TrackingStop::kMaxFrames;
      break;
    }
    const FrameRead r = source.next(frame);
    if (r == FrameRead::kEnd || r == FrameRead::kDisconnected) {
      out.stop = r == FrameRead::kEnd ? TrackingStop::kEndOfStream : TrackingStop::kDisconnected;
      out.message = source.endMessage();
      break;
    }
    if (r == FrameRead::kDropped) {
      tracker.countDropped();
      if (on_skipped) on_skipped(frame, "could not be read");
      advance();
      continue;
    }
    if (frame.image.cols != cam.width || frame.image.rows != cam.height) {
      // A stream that changes size is refused; a folder may hold a stray image of another size.
      if (source.kind() != FrameSourceKind::kImageFolder)
        checkFrameSize(frame.image, cam.width, cam.height, source.description(), camera_what);
      tracker.countDropped();
      if (on_skipped)
        on_skipped(frame, std::to_string(frame.image.cols) + "x" + std::to_string(frame.image.rows) +
                              " but the camera calibration " + camera_what + " is " + std::to_string(cam.width) + "x" +
                              std::to_string(cam.height));
      advance();
      continue;
    }
    const TrackedFrame t = tracker.process(frame.image, frame.index, frame.timestamp_s,
                                           reading_of ? reading_of(frame) : Eigen::VectorXd());
    ++out.processed;
    on_frame(frame, t);
    advance();
  }
  return out;
}

}  // namespace armcal
