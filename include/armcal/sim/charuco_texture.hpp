// armcal/sim/charuco_texture.hpp — a printed ChArUco board as an analytic PlanarTexture.
//
// The board is OpenCV's cv::aruco::CharucoBoard (squares_x × squares_y squares of side `square`,
// markers of side `marker` from `dictionary` in the white squares, OpenCV's marker ids and layout).
// The texture's frame is the board's own object frame as OpenCV defines it (the frame of
// board->chessboardCorners and board->objPoints, so estimatePoseCharucoBoard / solvePnP on those
// points returns cam_T_target for the pose the board was rendered at). The layout is not
// re-derived: squares and markers are read from the CharucoBoard object, each marker's cells from
// cv::aruco::drawMarker at one pixel per cell, so the texture matches what OpenCV prints and detects.
// In OpenCV 4.6 that frame has its origin at the board's outer corner beside marker 0, x along the
// first row of squares, y down the columns and z = x × y into the board (like the chessboard
// `target` frame, but offset by one square: corner id 0 is at (square, square, 0)); the printed
// face looks toward −z, the default PrintedFace::kNegativeZ of computeRenderTruth.
//
//   auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250);
//   armcal::CharucoTexture board(5, 7, 0.04, 0.02, dict, 0.01);
//   cv::Mat img = armcal::renderPlanarTarget(cam, board, cam_T_target);
//   auto truth = armcal::computeRenderTruth(cam, cam_T_target, board.corners());
#pragma once

#include <Eigen/Core>
#include <opencv2/aruco/charuco.hpp>
#include <vector>

#include "armcal/sim/planar_texture.hpp"

namespace armcal {

/// A ChArUco board (OpenCV layout) with a white margin, reflectance 0 (black) / 1 (white).
class CharucoTexture : public PlanarTexture {
 public:
  /// @param squares_x, squares_y squares (≥ 2 each)   @param square square side, metres (> 0)
  /// @param marker marker side, metres (0 < marker < square)   @param dictionary the markers' dictionary
  /// @param margin white border around the squares, metres (≥ 0). Throws InputError on bad values.
  CharucoTexture(int squares_x, int squares_y, double square, double marker, cv::Ptr<cv::aruco::Dictionary> dictionary,
                 double margin);

  double reflectance(double x, double y) const override;
  PlaneBounds bounds() const override;

  /// ChArUco corners (board->chessboardCorners) in the board frame, metres, index = corner id.
  std::vector<Eigen::Vector3d> corners() const;
  /// Corners of every marker (board->objPoints: 4 per marker, OpenCV's order), metres.
  const std::vector<std::vector<cv::Point3f>>& markerCorners() const { return board_->objPoints; }
  /// Marker ids, parallel to markerCorners().
  const std::vector<int>& markerIds() const { return board_->ids; }
  /// The OpenCV board.
  const cv::Ptr<cv::aruco::CharucoBoard>& board() const { return board_; }

 private:
  struct Marker {
    double x0, y0;          // corner 0 (plane)
    double ux, uy, vx, vy;  // unit-cell steps: corner0 → corner1 / corner0 → corner3, divided by cells
    double min_x, min_y, max_x, max_y;
    cv::Mat1b cells;  // (markerSize + 2)², 255 = white
  };
  cv::Ptr<cv::aruco::CharucoBoard> board_;
  int squares_x_, squares_y_;
  double square_, margin_;
  double x0_, y0_;                     // board-frame origin of square (0, 0)
  std::vector<unsigned char> white_;   // per square: 1 = white square (holds a marker)
  std::vector<int> marker_of_square_;  // per square: marker index or -1
  std::vector<Marker> markers_;
};

}  // namespace armcal
