#include "armcal/devices/frame_source.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/devices/genicam_source.hpp"

namespace armcal {

namespace fs = std::filesystem;

namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff" ||
         ext == ".pgm";
}

class FolderSource : public FrameSource {
 public:
  FolderSource(const fs::path& dir, double fps) : dir_(dir), fps_(fps) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && isImageFile(e.path())) files_.push_back(e.path());
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw InputError(dir.string() + ": no image files (.png .jpg .bmp .tif .pgm) in the folder");
    cv::Mat first = cv::imread(files_.front().string(), cv::IMREAD_UNCHANGED);
    if (!first.empty()) size_ = first.size();
  }
  FrameRead next(Frame& f) override {
    if (pos_ >= files_.size()) return FrameRead::kEnd;
    const std::size_t i = pos_++;
    f.index = i;
    f.name = files_[i].filename().string();
    f.timestamp_s = static_cast<double>(i) / fps_;
    f.image = cv::imread(files_[i].string(), cv::IMREAD_GRAYSCALE);
    f.colour = cv::Mat();
    f.device_timestamp_ns = 0;
    return f.image.empty() ? FrameRead::kDropped : FrameRead::kFrame;
  }
  FrameSourceKind kind() const override { return FrameSourceKind::kImageFolder; }
  std::string description() const override {
    return "image folder '" + dir_.string() + "' (" + std::to_string(files_.size()) + " images)";
  }
  cv::Size frameSize() const override { return size_; }
  std::size_t frameCount() const override { return files_.size(); }

 private:
  fs::path dir_;
  double fps_;
  std::vector<fs::path> files_;
  std::size_t pos_ = 0;
  cv::Size size_{0, 0};
};

class CaptureSource : public FrameSource {
 public:
  CaptureSource(const std::string& spec, bool camera, const FrameSourceOptions& o)
      : spec_(spec), camera_(camera), o_(o) {
    if (camera && std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); })) {
      cap_.open(std::stoi(spec), cv::CAP_V4L2);
      if (!cap_.isOpened()) cap_.open(std::stoi(spec), cv::CAP_ANY);
    } else {
      // Video files: FFmpeg first (it also reads a truncated AVI whose index is missing), then
      // whatever backend OpenCV has.
      cap_.open(spec, camera ? cv::CAP_V4L2 : cv::CAP_FFMPEG);
      if (!cap_.isOpened()) cap_.open(spec, cv::CAP_ANY);
    }
    if (!cap_.isOpened()) {
      throw InputError(camera ? "camera '" + spec +
                                    "': cannot be opened (no such device, or it is busy or not a "
                                    "video capture device)"
                              : spec + ": cannot be opened as a video (unknown container or codec)");
    }
    if (camera && o.camera_width > 0 && o.camera_height > 0) {
      cap_.set(cv::CAP_PROP_FRAME_WIDTH, o.camera_width);
      cap_.set(cv::CAP_PROP_FRAME_HEIGHT, o.camera_height);
    }
    size_ = cv::Size(static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH)),
                     static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT)));
    fps_ = cap_.get(cv::CAP_PROP_FPS);
    const double count = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    frame_count_ = count > 0 ? static_cast<long>(count) : -1;
  }
  FrameRead next(Frame& f) override {
    if (ended_) return camera_ ? FrameRead::kDisconnected : FrameRead::kEnd;
    cv::Mat img;
    const bool ok = cap_.read(img) && !img.empty();
    if (!ok) {
      if (!camera_) {
        ended_ = true;
        if (frame_count_ > 0 && read_ < frame_count_) {
          end_message_ = spec_ + ": the video ended after " + std::to_string(read_) + " of its " +
                         std::to_string(frame_count_) + " announced frames (truncated or damaged file)";
        }
        return FrameRead::kEnd;
      }
      ++index_;
      if (++failures_ >= o_.max_consecutive_failures) {
        ended_ = true;
        end_message_ = "camera '" + spec_ + "' stopped delivering frames (" + std::to_string(failures_) +
                       " failed reads in a row after " + std::to_string(read_) + " frames): disconnected?";
        return FrameRead::kDisconnected;
      }
      return FrameRead::kDropped;
    }
    failures_ = 0;
    f.index = index_++;
    ++read_;
    f.name = "frame " + std::to_string(f.index);
    if (camera_) {
      const auto now = std::chrono::steady_clock::now();
      if (read_ == 1) start_ = now;
      f.timestamp_s = std::chrono::duration<double>(now - start_).count();
    } else {
      // Frame index / container frame rate: exact for constant-rate files, whereas POS_MSEC
      // means "after this read" for some backends. Without a rate, POS_MSEC is used.
      f.timestamp_s = fps_ > 0 ? static_cast<double>(f.index) / fps_ : cap_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    }
    f.device_timestamp_ns = 0;
    if (img.channels() == 3) {
      cv::cvtColor(img, f.image, cv::COLOR_BGR2GRAY);
      f.colour = img;
    } else {
      f.image = img;
      f.colour = cv::Mat();
    }
    if (size_.width == 0) size_ = f.image.size();
    return FrameRead::kFrame;
  }
  FrameSourceKind kind() const override { return camera_ ? FrameSourceKind::kCamera : FrameSourceKind::kVideoFile; }
  std::string description() const override {
    std::string d = (camera_ ? "camera '" : "video '") + spec_ + "' (" + sizeText(size_.width, size_.height);
    if (fps_ > 0) d += ", " + std::to_string(static_cast<int>(std::lround(fps_))) + " fps";
    if (frame_count_ > 0) d += ", " + std::to_string(frame_count_) + " frames";
    return d + ")";
  }
  cv::Size frameSize() const override { return size_; }
  std::size_t frameCount() const override {
    return !camera_ && frame_count_ > 0 ? static_cast<std::size_t>(frame_count_) : 0;
  }
  std::string endMessage() const override { return end_message_; }

 private:
  std::string spec_;
  bool camera_;
  FrameSourceOptions o_;
  cv::VideoCapture cap_;
  cv::Size size_{0, 0};
  double fps_ = 0;
  long frame_count_ = -1;
  long read_ = 0;
  std::size_t index_ = 0;
  int failures_ = 0;
  bool ended_ = false;
  std::string end_message_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

void checkFrameSize(const cv::Mat& frame, int width, int height, const std::string& what,
                    const std::string& camera_what) {
  if (frame.cols != width || frame.rows != height) {
    throw InputError(what + ": frames are " + sizeText(frame.cols, frame.rows) + " but the camera calibration " +
                     camera_what + " is " + sizeText(width, height));
  }
}

void FrameSource::trigger() {
  throw InputError(description() + ": takes no software trigger (only a GenICam camera opened with trigger=software)");
}

void FrameSource::requireSize(int width, int height, const std::string& camera_what) const {
  const cv::Size s = frameSize();
  if (s.width <= 0 || s.height <= 0) return;
  if (s.width != width || s.height != height) {
    throw InputError(description() + ": frames are " + sizeText(s.width, s.height) + " but the camera calibration " +
                     camera_what + " is " + sizeText(width, height));
  }
}

std::unique_ptr<FrameSource> openFrameSource(const std::string& spec, const FrameSourceOptions& options) {
  if (!(options.folder_fps > 0)) throw InputError("frame source: folder_fps must be > 0");
  if (options.max_consecutive_failures < 1) throw InputError("frame source: max_consecutive_failures must be ≥ 1");
  if (spec.empty())
    throw InputError("frame source: empty name (give a folder, a video file, a camera index or aravis:)");
  if (isGenICamSpec(spec)) return openGenICamSource(parseGenICamSpec(spec));
  const bool digits = std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); });
  if (digits) return std::make_unique<CaptureSource>(spec, true, options);
  if (spec.rfind("/dev/video", 0) == 0) {
    if (!fs::exists(spec)) throw InputError("camera '" + spec + "': no such device");
    return std::make_unique<CaptureSource>(spec, true, options);
  }
  const fs::path p(spec);
  if (!fs::exists(p)) throw InputError(spec + ": no such file or folder");
  if (fs::is_directory(p)) return std::make_unique<FolderSource>(p, options.folder_fps);
  return std::make_unique<CaptureSource>(spec, false, options);
}

}  // namespace armcal
