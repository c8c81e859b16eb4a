// armcal/sim/chessboard_texture.hpp — a printed chessboard as an analytic PlanarTexture.
//
// The board has `cols × rows` *inner* corners (OpenCV's patternSize), i.e. (cols+1) × (rows+1)
// squares of side `square` metres, surrounded by a white margin. It lives in the `target` frame of
// docs/conventions.md: origin at the first inner corner, x along the first row of corners, y along
// the columns, z = x × y into the board. Inner corner i = r·cols + c is at (c·S, r·S, 0). The
// square at the board's (−x, −y) corner, x ∈ [−S, 0], y ∈ [−S, 0], is black; colours alternate.
//
//   armcal::ChessboardTexture board(6, 8, 0.020, 0.010);  // the paper's 7×9 squares of 20 mm
//   std::vector<Eigen::Vector3d> target_p = board.corners(); // 48 inner corners, metres
//   cv::Mat img = armcal::renderPlanarTarget(cam, board, cam_T_target);
#pragma once

#include <Eigen/Core>
#include <vector>

#include "armcal/sim/planar_texture.hpp"

namespace armcal {

/// A chessboard with cols × rows inner corners, square side and white margin in metres.
class ChessboardTexture : public PlanarTexture {
 public:
  /// @param cols   inner corners along x (≥ 2)          @param rows   inner corners along y (≥ 2)
  /// @param square square side, metres (> 0)            @param margin white border around the squares, metres (≥ 0)
  /// Throws InputError on invalid values.
  ChessboardTexture(int cols, int rows, double square, double margin);

  /// 0 on black squares, 1 on white squares and in the margin.
  double reflectance(double x, double y) const override;
  /// The sheet: squares plus margin, [−S − m, cols·S + m] × [−S − m, rows·S + m].
  PlaneBounds bounds() const override;

  /// Inner corners in the target frame, metres, index r·cols + c (OpenCV's order).
  std::vector<Eigen::Vector3d> corners() const;

  int cols() const { return cols_; }         ///< Inner corners along x.
  int rows() const { return rows_; }         ///< Inner corners along y.
  double square() const { return square_; }  ///< Square side, metres.
  double margin() const { return margin_; }  ///< White margin, metres.

 private:
  int cols_, rows_;
  double square_, margin_;
};

}  // namespace armcal
