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

// Next pyramid level: every 2x2 block averaged (an odd last row/column is dropped), so that pixel
// centre x of the half image lies at 2x + 0.5 of the finer one. cv::resize takes its exact-2x
// area fast path here (~1 ms for 5 MP, against ~14 ms for INTER_AREA at a non-integer scale).
cv::Mat halve(const cv::Mat& img) {
  const cv::Mat even = img(cv::Rect(0, 0, img.cols & ~1, img.rows & ~1));
  cv::Mat half;
  cv::resize(even, half, cv::Size(even.cols / 2, even.rows / 2), 0, 0, cv::INTER_AREA);
  return half;
}

}  // namespace

int chessboardSearchLevel(cv::Size image_size, int max_search_side) {
  int level = 0;
  if (max_search_side <= 0) return 0;
  for (int w = image_size.width, h = image_size.height; std::max(w, h) > max_search_side && std::min(w, h) / 2 >= 8;
       w /= 2, h /= 2) {
    ++level;
  }
  return level;
}

ChessboardDetection detectChessboard(const cv::Mat& gray, const ChessboardDetectorOptions& o) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InputError("detectChessboard: expected a non-empty 8-bit grey image");
  }
  if (o.cols < 2 || o.rows < 2) {
    throw InputError("detectChessboard: need at least 2x2 inner corners, got " + std::to_string(o.cols) + "x" +
                     std::to_string(o.rows));
  }
  const cv::Size pattern(o.cols, o.rows);
  ChessboardDetection d;
  const int first = chessboardSearchLevel(gray.size(), o.max_search_side);
  std::vector<cv::Mat> pyramid{gray};
  for (int k = 1; k <= first; ++k) pyramid.push_back(halve(pyramid.back()));
  const int last = o.full_resolution_fallback ? 0 : first;
  for (int k = first; k >= last && !d.found; --k) {
    std::vector<cv::Point2f> c;
    if (!cv::findChessboardCorners(pyramid[static_cast<std::size_t>(k)], pattern, c, o.find_flags)) continue;
    const float s = static_cast<float>(1 << k);  // pixel centres: x_full = (x_k + 0.5)·2^k − 0.5
    for (auto& p : c) p = cv::Point2f((p.x + 0.5f) * s - 0.5f, (p.y + 0.5f) * s - 0.5f);
    d.found = true;
    d.corners = std::move(c);
    d.search_scale = 1.0 / s;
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
