#include "armcal/capture/sample_acquisition.hpp"

#include "armcal/capture/sharpness.hpp"
#include "armcal/core/error.hpp"

namespace armcal {

void SampleOptions::validate() const {
  if (frames < 1) throw InputError("--frames: expected at least 1, got " + std::to_string(frames));
  if (flush_frames < 0) throw InputError("--flush-frames: expected 0 or more, got " + std::to_string(flush_frames));
  if (!(exposure_tolerance_rad >= 0)) throw InputError("--exposure-tolerance-deg: expected a value >= 0");
  if (view.min_markers < 1)
    throw InputError("--min-markers: expected at least 1, got " + std::to_string(view.min_markers));
  if (!(view.margin_px >= 0)) throw InputError("--margin-px: expected a value >= 0");
  if (max_dropped < 1) throw InputError("max dropped frames: expected at least 1");
}

namespace {

Frame nextFrame(FrameSource& source, const SampleOptions& o) {
  Frame f;
  for (int dropped = 0; dropped < o.max_dropped;) {
    switch (source.next(f)) {
      case FrameRead::kFrame:
        return f;
      case FrameRead::kDropped:
        ++dropped;
        break;
      case FrameRead::kEnd:
        throw DeviceError(source.description() + ": the frame source ended" +
                          (source.endMessage().empty() ? "" : " (" + source.endMessage() + ")"));
      case FrameRead::kDisconnected:
        throw DeviceError(source.description() + ": the camera stopped delivering frames" +
                          (source.endMessage().empty() ? "" : " (" + source.endMessage() + ")"));
    }
  }
  throw DeviceError(source.description() + ": " + std::to_string(o.max_dropped) +
                    " frames in a row were dropped or incomplete");
}

}  // namespace

std::vector<Frame> grabFreshFrames(FrameSource& source, int count, const SampleOptions& options) {
  if (!source.softwareTriggered()) {
    for (int k = 0; k < options.flush_frames; ++k) nextFrame(source, options);
  }
  std::vector<Frame> frames;
  for (int k = 0; k < count; ++k) frames.push_back(nextFrame(source, options));
  return frames;
}

AcquiredSample acquireSample(JointSource& joints, FrameSource& source, const CameraModel& camera, const MarkerMap& map,
                             const SampleOptions& options) {
  AcquiredSample s;
  s.before = joints.read();
  std::vector<Frame> frames = grabFreshFrames(source, options.frames, options);
  s.after = joints.read();
  std::vector<cv::Mat> images;
  for (const Frame& f : frames) {
    checkFrameSize(f.image, camera.width, camera.height, source.description(), "the capture's camera");
    images.push_back(f.image);
  }
  const std::size_t best = sharpestFrame(images);
  s.frame = frames[best];
  s.sharpness = imageSharpness(s.frame.image);
  const CheckVerdict still = jointsUnchanged(s.before.q, s.after.q, options.exposure_tolerance_rad);
  const MarkerDetections det = detectMapMarkers(s.frame.image, map, camera, options.detector);
  s.view = checkMapView(det, camera, options.view);
  if (!still.ok) {
    s.reason = still.reason;
  } else if (!s.view.ok) {
    s.reason = s.view.reason;
  } else {
    s.ok = true;
    s.reason = s.view.reason;
  }
  return s;
}

DatasetSample AcquiredSample::toDatasetSample(const std::string& name, bool held_out) const {
  DatasetSample d;
  d.name = name;
  d.q.assign(before.q.data(), before.q.data() + before.q.size());
  d.held_out = held_out;
  if (frame.device_timestamp_ns != 0) d.device_timestamp_ns = frame.device_timestamp_ns;
  d.joints_time_s = std::array<double, 2>{before.timestamp_s, after.timestamp_s};
  return d;
}

}  // namespace armcal
