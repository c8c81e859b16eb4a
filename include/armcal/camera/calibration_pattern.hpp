// armcal/camera/calibration_pattern.hpp — the printed target a calibration uses.
//
// A chessboard is `cols × rows` inner corners of side `square` metres; a ChArUco board is
// `squares_x × squares_y` squares of side `square` with ArUco markers of side `marker` from
// `dictionary` (OpenCV's cv::aruco::CharucoBoard layout and corner ids). Object points are in the
// `target` frame of docs/conventions.md: chessboard corner i = r·cols + c at (c·S, r·S, 0); ChArUco
// corner ids and positions are OpenCV's (board->chessboardCorners).
//
//   armcal::CalibrationPattern p = armcal::CalibrationPattern::chessboard(9, 6, 0.025);
//   std::vector<cv::Point3f> target_p = p.chessboardPoints();
#pragma once

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace armcal {

/// Kind of calibration target.
enum class PatternKind { kChessboard, kCharuco };

/// A calibration target: chessboard or ChArUco board.
struct CalibrationPattern {
  PatternKind kind = PatternKind::kChessboard;  ///< Chessboard or ChArUco.
  int cols = 0;                                 ///< Chessboard: inner corners along a row.
  int rows = 0;                                 ///< Chessboard: inner corners along a column.
  int squares_x = 0;                            ///< ChArUco: squares along x.
  int squares_y = 0;                            ///< ChArUco: squares along y.
  double square = 0;                            ///< Square side, metres.
  double marker = 0;                            ///< ChArUco: marker side, metres (< square).
  std::string dictionary_name;                  ///< ChArUco: dictionary name as the user gave it, e.g. "DICT_6X6_250".
  cv::Ptr<cv::aruco::Dictionary> dictionary;    ///< ChArUco: the dictionary (armcal::loadDictionary resolves names).

  /// A chessboard pattern (inner corners, metres).
  static CalibrationPattern chessboard(int cols, int rows, double square);
  /// A ChArUco pattern (squares, metres, dictionary and its name).
  static CalibrationPattern charuco(int squares_x, int squares_y, double square, double marker,
                                    cv::Ptr<cv::aruco::Dictionary> dictionary, const std::string& dictionary_name);

  /// Throws InputError with the offending option (e.g. "--square: must be positive, got -0.02")
  /// for non-positive sizes, fewer than 2 corners/squares, marker ≥ square, missing dictionary or
  /// a dictionary with fewer markers than the board needs. With `where` (a file or a target spec)
  /// the message names the field instead: "<where>: field 'square': ...".
  void validate(const std::string& where = {}) const;
  /// Chessboard object points, target frame, metres, OpenCV's corner order.
  std::vector<cv::Point3f> chessboardPoints() const;
  /// The OpenCV ChArUco board (validate() first).
  cv::Ptr<cv::aruco::CharucoBoard> charucoBoard() const;
  /// Number of corners a full view shows (cols·rows, or (squares_x − 1)·(squares_y − 1)).
  int cornerCount() const;
  /// One-line description, e.g. "chessboard 9x6 inner corners, square 0.025 m".
  std::string describe() const;
};

}  // namespace armcal
