// armcal/devices/frame_source.hpp — a sequence of frames: an image folder, a video file, a camera.
//
// `openFrameSource(spec)` decides from `spec` what to read:
//   * "aravis:…"           → a GenICam camera (GigE Vision / USB3 Vision) through Aravis, with its
//                            settings after `?` (see genicam_source.hpp); timestamps from the
//                            camera's clock;
//   * a directory          → its image files (.png .jpg .jpeg .bmp .tif .tiff .pgm), sorted by name;
//                            timestamps are index / `folder_fps`;
//   * a number ("0", "2")  → a live camera by V4L2 device index (cv::VideoCapture); timestamps are
//                            seconds since the first frame (steady clock);
//   * "/dev/videoN"        → a live camera by device path;
//   * any other file       → a video file (cv::VideoCapture); timestamps from CAP_PROP_POS_MSEC.
// Opening fails with InputError naming `spec` when it does not exist or cannot be opened.
// `next()` never throws for a bad frame: an unreadable image in a folder, or a read that fails on a
// camera, is kDropped (the caller counts it and goes on); a camera that fails
// `max_consecutive_failures` reads in a row is kDisconnected; a video or a folder that is exhausted
// is kEnd (a video that ends before its announced frame count says so in `endMessage()`).
//
//   auto src = armcal::openFrameSource("run.avi");
//   src->requireSize(cam.width, cam.height, "camera.yaml");   // refuse another size, naming both
//   armcal::Frame f;
//   while (src->next(f) == armcal::FrameRead::kFrame) process(f.image, f.timestamp_s);
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// One frame of a sequence.
struct Frame {
  cv::Mat image;                         ///< The frame as 8-bit grey (CV_8UC1), used for detection.
  cv::Mat colour;                        ///< BGR (CV_8UC3) for overlays when the source is colour, else empty.
  double timestamp_s = 0;                ///< Time of the frame [s] (see openFrameSource for its origin).
  std::int64_t device_timestamp_ns = 0;  ///< The camera's own timestamp [ns] (0 when it gives none).
  std::size_t index = 0;                 ///< 0-based position in the sequence (counting dropped frames).
  std::string name;                      ///< File name for folders, "frame N" otherwise.
};

/// Outcome of FrameSource::next.
enum class FrameRead {
  kFrame,         ///< `frame` holds the next frame.
  kDropped,       ///< This frame could not be read; the sequence continues.
  kEnd,           ///< End of the folder or video.
  kDisconnected,  ///< The camera stopped delivering frames.
};

/// What a source reads from.
enum class FrameSourceKind { kImageFolder, kVideoFile, kCamera };

/// Options of openFrameSource (defaults in brackets).
struct FrameSourceOptions {
  double folder_fps = 23.0;           ///< Frame rate assumed for image folders [23 fps, the paper's camera].
  int max_consecutive_failures = 25;  ///< Failed camera reads in a row that mean "disconnected" [25].
  int camera_width = 0;               ///< Resolution to request from a live camera (0 = its default).
  int camera_height = 0;
};

/// A sequence of frames (see the header comment).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Reads the next frame into `frame`.
  virtual FrameRead next(Frame& frame) = 0;
  /// Kind of source.
  virtual FrameSourceKind kind() const = 0;
  /// "image folder 'x' (12 images)", "video 'run.avi' (2430x1984, 23 fps, 300 frames)", "camera 0".
  virtual std::string description() const = 0;
  /// Frame size announced by the source (0×0 when unknown before the first frame).
  virtual cv::Size frameSize() const = 0;
  /// Frames in the whole sequence when the source knows it (an image folder's images, a video's
  /// announced frame count); 0 for a live camera or when unknown.
  virtual std::size_t frameCount() const { return 0; }
  /// Why the sequence ended, when it ended abnormally (else empty).
  virtual std::string endMessage() const { return {}; }
  /// Frames the device sent that never reached the reader (buffer pool exhausted, lost in
  /// transport); 0 for sources that cannot tell.
  virtual std::size_t droppedFrames() const { return 0; }
  /// Frames that arrived incomplete (missing packets) and were returned as kDropped.
  virtual std::size_t incompleteFrames() const { return 0; }
  /// True when the source delivers a frame only after trigger() (a software-triggered camera;
  /// next() then triggers by itself when no trigger is pending).
  virtual bool softwareTriggered() const { return false; }
  /// Requests one frame now (software trigger); the next call of next() returns it. Throws
  /// InputError naming the source when it is not software-triggered.
  virtual void trigger();
  /// Throws InputError naming both sizes and `camera_what` when the source's frames are not
  /// width × height (checked against frameSize(); sources that cannot tell are checked per frame
  /// by the caller with checkFrameSize).
  void requireSize(int width, int height, const std::string& camera_what) const;
};

/// Throws InputError "<what>: frame is W×H but the camera calibration <camera_what> is w×h".
void checkFrameSize(const cv::Mat& frame, int width, int height, const std::string& what,
                    const std::string& camera_what);

/// Opens `spec` (see the header comment). Throws InputError when it cannot be opened.
std::unique_ptr<FrameSource> openFrameSource(const std::string& spec, const FrameSourceOptions& options = {});

}  // namespace armcal
