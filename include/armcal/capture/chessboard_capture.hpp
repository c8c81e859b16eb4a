// armcal/capture/chessboard_capture.hpp — capture chessboard views for a camera calibration until
// they cover the image.
//
// `armcal calibrate --capture SPEC` (chessboards): frames come from a live source while the user
// moves the board. A frame becomes a view when the board is found, it has been held still (every
// corner within `still_px` of where it was in the previous frame: no motion blur) and it adds
// something — at least `min_new_cells` cells of the coverage grid no corner has covered yet
// (image_coverage.hpp) or, once the grid is covered, any view with the board moved by `min_move_px`
// since the last one, up to the count. Each view is
// saved as an image (atomically) so the calibration runs on files like any other. The status
// callback gets the grid ('#' covered, '.' not) and where the gaps are; the capture stops when
// `stop_rule` is met (coverage share and view count), at `max_frames`, or when stop() says so.
//
//   armcal::ChessboardCaptureOptions o;  o.stop_rule = {0.8, 15};
//   auto files = armcal::runChessboardCapture(*source, pattern, "calib/", o, show, ctrl_c);
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "armcal/camera/calibration_pattern.hpp"
#include "armcal/camera/chessboard_detector.hpp"
#include "armcal/capture/image_coverage.hpp"
#include "armcal/devices/frame_source.hpp"

namespace armcal {

/// Options of runChessboardCapture (defaults in brackets).
struct ChessboardCaptureOptions {
  CoverageStopRule stop_rule;  ///< Enough: 80 % of the grid and 15 views.
  int grid_cols = 8;           ///< Coverage grid [8 × 6].
  int grid_rows = 6;
  double still_px = 1.0;               ///< Largest corner motion from the previous frame, px [1].
  int min_new_cells = 1;               ///< New grid cells a view must cover while the grid is incomplete [1].
  double min_move_px = 20;             ///< Some corner must have moved this far from the last saved view [20 px].
  long max_frames = 0;                 ///< Give up after this many frames [0: never].
  ChessboardDetectorOptions detector;  ///< cols/rows are set from the pattern.
  /// Throws InputError naming the option.
  void validate() const;
};

/// What the terminal shows after each frame.
struct ChessboardCaptureStatus {
  bool found = false;      ///< The board is in the current frame.
  int views = 0;           ///< Views saved.
  double coverage = 0;     ///< Share of the grid covered.
  std::string grid;        ///< The grid, '#' covered, '.' not (ImageCoverage::toText).
  std::string uncovered;   ///< Where the gaps are ("top-left, bottom-right").
  std::string last_event;  ///< "view 7 saved (+3 cells)" / "hold still" / "".
};

/// Runs the capture (see the header comment); returns the saved image files, in order
/// (`image_dir`/view_000.png …). Throws InputError for a non-chessboard pattern, DeviceError when
/// the camera stops delivering frames.
std::vector<std::filesystem::path> runChessboardCapture(
    FrameSource& source, const CalibrationPattern& pattern, const std::filesystem::path& image_dir,
    const ChessboardCaptureOptions& options, const std::function<void(const ChessboardCaptureStatus&)>& status,
    const std::function<bool()>& stop);

}  // namespace armcal
