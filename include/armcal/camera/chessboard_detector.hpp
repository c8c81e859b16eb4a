// armcal/camera/chessboard_detector.hpp — fast, sub-pixel chessboard corner detection.
//
// OpenCV's cv::findChessboardCorners costs grows quickly with the image size (seconds on a 5 MP
// frame). detectChessboard finds the board on a copy shrunk so that its longer side is at most
// `max_search_side` pixels (INTER_AREA), maps the corners back to full resolution with the
// pixel-centre convention (x_full = (x_small + 0.5)/s − 0.5), and refines them with cv::cornerSubPix
// on the full-resolution image. The refinement window is the configured half-size, clamped to 40 %
// of the smallest spacing between neighbouring corners so that it never reaches the next corner
// (OpenCV's sample uses a fixed 11 px half window, which on small or steeply tilted boards takes in
// neighbouring edges: on OpenCV's left01..14 the clamp halves the RMS, 0.41 → 0.18 px, and
// left02 stops being an outlier).
// When the shrunk search fails, the full-resolution image is searched as well
// (`full_resolution_fallback`), so small boards far away are still found.
//
//   armcal::ChessboardDetectorOptions opt;
//   opt.cols = 9; opt.rows = 6;                      // inner corners
//   armcal::ChessboardDetection d = armcal::detectChessboard(gray, opt);
//   if (d.found) use(d.corners);                     // cols·rows corners, OpenCV's order, px
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace armcal {

/// Options of detectChessboard.
struct ChessboardDetectorOptions {
  int cols = 0;                 ///< Inner corners along a row (OpenCV patternSize.width).
  int rows = 0;                 ///< Inner corners along a column (patternSize.height).
  int max_search_side = 1280;   ///< Longer side of the search image, px; 0 = search at full size. Default 1280.
  bool full_resolution_fallback = true;  ///< Search the full image when the shrunk search fails. Default true.
  int find_flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
                                ///< cv::findChessboardCorners flags. Default ADAPTIVE_THRESH|NORMALIZE_IMAGE|FAST_CHECK.
  int subpix_half_window = 11;  ///< Largest cornerSubPix half window, px (window 2·h+1). Default 11.
  bool adaptive_window = true;  ///< Clamp the half window to 40 % of the corner spacing (false: always
                                ///< subpix_half_window, as OpenCV's calibration sample). Default true.
  cv::TermCriteria subpix_criteria{cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4};
                                ///< cornerSubPix stopping rule. Default 30 iterations or 1e-4 px.
};

/// Result of detectChessboard.
struct ChessboardDetection {
  bool found = false;               ///< All cols·rows corners were found.
  std::vector<cv::Point2f> corners; ///< Sub-pixel corners, full-resolution pixels, OpenCV's order.
  double search_scale = 1;          ///< Scale of the image the board was found on (≤ 1).
  int half_window = 0;              ///< cornerSubPix half window used, px.
};

/// Finds the cols × rows inner corners of a chessboard in an 8-bit grey image. Throws
/// InputError when the image is empty or not 8-bit single channel, or cols/rows < 2.
ChessboardDetection detectChessboard(const cv::Mat& gray, const ChessboardDetectorOptions& options);

}  // namespace armcal
