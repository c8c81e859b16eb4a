// armcal/camera/chessboard_detector.hpp — fast, sub-pixel chessboard corner detection.
//
// cv::findChessboardCorners's cost grows with the image size (and its temporaries page-fault in
// fresh memory on every call), while cv::cornerSubPix needs only a rough start. detectChessboard
// therefore searches on a power-of-two pyramid: the image is halved (exact 2x2 area averages, an
// odd last row/column dropped) until its longer side is at most `max_search_side` pixels, the board
// is searched there, the corners are mapped back with the pixel-centre convention
// (x_full = (x_k + 0.5)·2^k − 0.5), and refined by cv::cornerSubPix on the full-resolution image.
// When the board is not found on that level (too small there), each finer level is searched in
// turn, down to the full image (`full_resolution_fallback`), so a small, distant board is still
// found, at a cost of at most 4/3 of one full-resolution search on top.
// The refinement window is the configured half-size, clamped to 40 % of the smallest spacing
// between neighbouring corners so that it never reaches the next corner (OpenCV's sample uses a
// fixed 11 px half window, which on small or steeply tilted boards takes in neighbouring edges: on
// OpenCV's left01..14 the clamp halves the RMS, 0.41 → 0.18 px, and left02 stops being an outlier).
//
// On the 5 MP renders of bench/bench_calibration.cpp (squares of 100–150 px) the search runs on the
// 607×496 level: ~4 ms per frame against ~15 ms for findChessboardCorners + cornerSubPix at full
// resolution, with the same sub-pixel corners (docs/calibration.md).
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
  int cols = 0;                          ///< Inner corners along a row (OpenCV patternSize.width).
  int rows = 0;                          ///< Inner corners along a column (patternSize.height).
  int max_search_side = 640;             ///< The image is halved until its longer side is at most this, px, and
                                         ///< searched there first; 0 = search at full size. Default 640.
  bool full_resolution_fallback = true;  ///< When the board is not found on the first level, search each
                                         ///< finer level down to the full image. Default true.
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
  bool found = false;                ///< All cols·rows corners were found.
  std::vector<cv::Point2f> corners;  ///< Sub-pixel corners, full-resolution pixels, OpenCV's order.
  double search_scale = 1;           ///< Scale of the pyramid level the board was found on (1, 1/2, 1/4, ...).
  int half_window = 0;               ///< cornerSubPix half window used, px.
};

/// Pyramid level (0 = full image) whose longer side is first at most max_search_side px when the
/// image is halved repeatedly (never below 8 px on the shorter side); 0 when max_search_side <= 0 or
/// the image is already small enough.
int chessboardSearchLevel(cv::Size image_size, int max_search_side);

/// Finds the cols × rows inner corners of a chessboard in an 8-bit grey image. Throws
/// InputError when the image is empty or not 8-bit single channel, or cols/rows < 2.
ChessboardDetection detectChessboard(const cv::Mat& gray, const ChessboardDetectorOptions& options);

}  // namespace armcal
