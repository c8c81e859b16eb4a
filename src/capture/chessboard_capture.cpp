#include "armcal/capture/chessboard_capture.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"

namespace armcal {

void ChessboardCaptureOptions::validate() const {
  stop_rule.validate();
  if (grid_cols < 1 || grid_rows < 1) throw InputError("--grid: expected at least 1x1 cells");
  if (!(still_px > 0)) throw InputError("--still-px: expected a value > 0");
  if (min_new_cells < 0) throw InputError("--min-new-cells: expected 0 or more");
  if (!(min_move_px >= 0)) throw InputError("--min-move-px: expected a value >= 0");
  if (max_frames < 0) throw InputError("--max-frames: expected 0 or more");
}

namespace {

double largestMotion(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  if (a.size() != b.size() || a.empty()) return 1e9;
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, static_cast<double>(cv::norm(a[i] - b[i])));
  return m;
}

}  // namespace

std::vector<std::filesystem::path> runChessboardCapture(
    FrameSource& source, const CalibrationPattern& pattern, const std::filesystem::path& image_dir,
    const ChessboardCaptureOptions& o, const std::function<void(const ChessboardCaptureStatus&)>& status,
    const std::function<bool()>& stop) {
  if (pattern.kind != PatternKind::kChessboard) {
    throw InputError("--capture: only chessboard patterns can be captured live (use --pattern chessboard)");
  }
  pattern.validate();
  o.validate();
  std::error_code ec;
  std::filesystem::create_directories(image_dir, ec);
  if (ec) throw InputError(image_dir.string() + ": cannot create the folder: " + ec.message());
  ChessboardDetectorOptions det = o.detector;
  det.cols = pattern.cols;
  det.rows = pattern.rows;
  std::vector<std::filesystem::path> saved;
  std::vector<cv::Point2f> previous, last_saved;
  ImageCoverage* coverage = nullptr;
  std::unique_ptr<ImageCoverage> owner;
  ChessboardCaptureStatus st;
  int dropped = 0;
  for (long frames = 0; !(stop && stop()) && (o.max_frames == 0 || frames < o.max_frames); ++frames) {
    Frame f;
    const FrameRead r = source.next(f);
    if (r == FrameRead::kDropped) {
      if (++dropped >= 25) throw DeviceError(source.description() + ": 25 frames in a row were dropped");
      continue;
    }
    if (r != FrameRead::kFrame) {
      throw DeviceError(source.description() + ": the camera stopped delivering frames" +
                        (source.endMessage().empty() ? "" : " (" + source.endMessage() + ")"));
    }
    dropped = 0;
    if (!coverage) {
      owner = std::make_unique<ImageCoverage>(f.image.size(), o.grid_cols, o.grid_rows);
      coverage = owner.get();
    }
    cv::Mat gray = f.image;
    if (gray.channels() == 3) cv::cvtColor(f.image, gray, cv::COLOR_BGR2GRAY);
    const ChessboardDetection d = detectChessboard(gray, det);
    st.found = d.found;
    st.last_event.clear();
    if (d.found) {
      const bool still = largestMotion(d.corners, previous) <= o.still_px;
      const bool moved = largestMotion(d.corners, last_saved) > o.min_move_px;
      const int fresh = coverage->newCells(d.corners);
      const bool complete = coverage->fraction() >= o.stop_rule.min_fraction;
      bool saved_now = false;
      if (!still) {
        st.last_event = "hold the board still";
      } else if (!moved) {
        st.last_event = "move the board to a new place";
      } else if (fresh >= o.min_new_cells || complete) {
        char name[32];
        std::snprintf(name, sizeof(name), "view_%03zu.png", saved.size());
        writeImage(image_dir / name, f.image, Overwrite::kAllow);
        saved.push_back(image_dir / name);
        coverage->add(d.corners);
        last_saved = d.corners;
        saved_now = true;
        st.last_event = "view " + std::to_string(saved.size()) + " saved (+" + std::to_string(fresh) + " cells)";
      } else {
        st.last_event = "covers nothing new: move the board towards the gaps";
      }
      previous = saved_now ? std::vector<cv::Point2f>() : d.corners;
    } else {
      previous.clear();
    }
    st.views = static_cast<int>(saved.size());
    st.coverage = coverage->fraction();
    st.grid = coverage->toText();
    st.uncovered = coverage->uncoveredRegions();
    if (status) status(st);
    if (o.stop_rule.done(*coverage, st.views)) break;
  }
  return saved;
}

}  // namespace armcal
