#include "armcal/camera/chessboard_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {

// Smallest distance between horizontally or vertically neighbouring corners, px.
double minSpacing(const std::vector<cv::Point2f>& c, int cols, int rows) {
  double best = 1e300;
  for (int r = 0; r < rows; ++r) {
    for (int col = 0; col < cols; ++col) {
      const cv::Point2f& p = c[static_cast<std::size_t>(r * cols + col)];
      if (col + 1 < cols) best = std::min(best, cv::norm(p - c[static_cast<std::size_t>(r * cols + col + 1)]));
      if (r + 1 < rows) best = std::min(best, cv::norm(p - c[static_cast<std::size_t>((r + 1) * cols + col)]));
    }
  }
  return best;
}

}  // namespace

ChessboardDetection detectChessboard(const cv::Mat& gray, const ChessboardDetectorOptions& o) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InputError("detectChessboard: expected a non-empty 8-bit grey image");
  }
  if (o.cols < 2 || o.rows < 2) {
    throw InputError("detectChessboard: need at least 2x2 inner corners, got " + std::to_string(o.cols) +
                     "x" + std::to_string(o.rows));
  }
  const cv::Size pattern(o.cols, o.rows);
  ChessboardDetection d;
  const int longer = std::max(gray.cols, gray.rows);
  if (o.max_search_side > 0 && longer > o.max_search_side) {
    const double s = static_cast<double>(o.max_search_side) / longer;
    cv::Mat small;
    cv::resize(gray, small, cv::Size(), s, s, cv::INTER_AREA);
    const double sx = static_cast<double>(small.cols) / gray.cols, sy = static_cast<double>(small.rows) / gray.rows;
    std::vector<cv::Point2f> c;
    if (cv::findChessboardCorners(small, pattern, c, o.find_flags)) {
      for (auto& p : c) {
        p.x = static_cast<float>((p.x + 0.5) / sx - 0.5);
        p.y = static_cast<float>((p.y + 0.5) / sy - 0.5);
      }
      d.found = true;
      d.corners = std::move(c);
      d.search_scale = s;
    }
  }
  if (!d.found && (o.full_resolution_fallback || o.max_search_side <= 0 || longer <= o.max_search_side)) {
    d.found = cv::findChessboardCorners(gray, pattern, d.corners, o.find_flags);
    d.search_scale = 1;
  }
  if (!d.found) {
    d.corners.clear();
    return d;
  }
  const double spacing = minSpacing(d.corners, o.cols, o.rows);
  d.half_window = o.adaptive_window
                      ? std::max(2, std::min(o.subpix_half_window, static_cast<int>(std::floor(0.4 * spacing))))
                      : o.subpix_half_window;
  cv::cornerSubPix(gray, d.corners, cv::Size(d.half_window, d.half_window), cv::Size(-1, -1), o.subpix_criteria);
  return d;
}

}  // namespace armcal
