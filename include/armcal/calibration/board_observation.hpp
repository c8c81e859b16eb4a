// armcal/calibration/board_observation.hpp — a chessboard or ChArUco board as the target of a fit.
//
// A board seen in an image gives the fits of the arm (hand-eye, identification) what a map gives
// them: target-frame 3-D points and their pixels (MapObservation, one corner per id,
// corners_per_id = 1). The corners are found by the detector of `armcal calibrate`
// (camera/calibration.hpp detectPattern, ChArUco corners refined again: refine_charuco_corners);
// their frame is the `target` frame of docs/conventions.md:
//
//   chessboard  corner id i = r·cols + c at (c·S, r·S, 0) — OpenCV's order, made the same in every
//               view: OpenCV orders a chessboard's corners by how the image shows them, so a board
//               turned by 180° (or its order mirrored) would give another frame. The order is
//               mirrored back when the board would be seen from behind, and reversed when the
//               squares the frame calls black (interior square (c, r) with c + r even; the square
//               beyond corner 0, at x, y < 0, is black) are lighter than the others. A board that
//               looks the same turned by 180° (cols + rows even) has no such frame and is refused
//               as a target (requireOrientableBoard).
//   ChArUco     OpenCV's CharucoBoard frame and corner ids: id k = r·(squares_x − 1) + c at
//               ((c + 1)·S, (r + 1)·S, 0), origin at the board's outer corner, z into the board.
//
// In both the printed face looks toward −z: a camera sees the board from its −z side.
//
//   armcal::BoardDetection d = armcal::detectBoard(gray, board, camera);
//   if (d.usable()) fit(d.observation, *d.cam_T_target);
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/calibration_pattern.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// Fewest board corners a view must show to enter a fit (ChArUco; a chessboard shows all or none).
constexpr int kMinBoardCorners = 6;

/// Throws InputError naming `where` when `board` cannot be a fit's target: a chessboard whose
/// cols + rows is even (it looks the same turned by 180°, so its views do not agree on a frame).
void requireOrientableBoard(const CalibrationPattern& board, const std::string& where);

/// Every corner of `board` in the target frame, metres, index = corner id (see the header comment).
std::vector<Eigen::Vector3d> boardCorners(const CalibrationPattern& board);

/// What one image shows of a board.
struct BoardDetection {
  MapObservation observation;                        ///< The corners found (ids, target frame, px); corners_per_id 1.
  std::optional<Pose> cam_T_target;                  ///< The board's pose from those corners (estimateCamTMap).
  std::string rejection;                             ///< Why the view cannot enter a fit, "" when it can.
  bool usable() const { return rejection.empty(); }  ///< True when rejection is empty.
};

/// Detects `board` in an 8-bit grey image of `camera` (detectPattern, default options but
/// refine_charuco_corners), puts a
/// chessboard's corners in the target frame's order and estimates the pose. Rejected (a reason,
/// no throw): the board not found, fewer than kMinBoardCorners corners, corners on one line, a
/// pose that fails. Throws InputError for an image that is empty, not 8-bit or not the camera's size.
BoardDetection detectBoard(const cv::Mat& gray, const CalibrationPattern& board, const CameraModel& camera);

/// The exact corners of `board` seen at cam_T_target (CameraModel::project): every corner in front
/// of the camera and inside the image shrunk by `margin_px`; none when the printed face looks away.
MapObservation projectBoard(const CalibrationPattern& board, const CameraModel& camera, const Pose& cam_T_target,
                            double margin_px = 0);

/// How `board` appears from cam_T_target against `criteria` (simulation planning): distance and
/// view angle are to the centre of the board's corners and its printed face (−z); markers_inside
/// counts the corners inside the image (criteria.margin_px) when the distance and angle are within
/// the criteria (else 0); usable when all are (min_marker_fraction does not apply).
MapView predictBoardView(const CalibrationPattern& board, const CameraModel& camera, const Pose& cam_T_target,
                         const ViewCriteria& criteria);

}  // namespace armcal
