#include "armcal/calibration/board_observation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "armcal/camera/calibration.hpp"
#include "armcal/core/error.hpp"

namespace armcal {

namespace {

void checkImage(const cv::Mat& gray, const CameraModel& camera) {
  if (gray.empty() || gray.type() != CV_8UC1) throw InputError("board detection: expected an 8-bit grey image");
  if (gray.cols != camera.width || gray.rows != camera.height) {
    throw InputError("board detection: the image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                     " px but the camera is " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
}

/// The observation of detected corners with their ids (target-frame points from boardCorners).
MapObservation observationOf(const std::vector<cv::Point2f>& px, const std::vector<int>& ids,
                             const std::vector<Eigen::Vector3d>& corners) {
  MapObservation obs;
  obs.corners_per_id = 1;
  for (std::size_t i = 0; i < px.size(); ++i) {
    obs.marker_ids.push_back(ids[i]);
    obs.map_p.push_back(corners[static_cast<std::size_t>(ids[i])]);
    obs.q_px.emplace_back(px[i].x, px[i].y);
  }
  return obs;
}

/// Bilinear grey level at a pixel position (pixel-centre convention), clamped to the image.
double greyAt(const cv::Mat& gray, const Eigen::Vector2d& q) {
  const double x = std::clamp(q.x(), 0.0, gray.cols - 1.0), y = std::clamp(q.y(), 0.0, gray.rows - 1.0);
  const int x0 = std::min(static_cast<int>(x), gray.cols - 2 < 0 ? 0 : gray.cols - 2);
  const int y0 = std::min(static_cast<int>(y), gray.rows - 2 < 0 ? 0 : gray.rows - 2);
  const int x1 = std::min(x0 + 1, gray.cols - 1), y1 = std::min(y0 + 1, gray.rows - 1);
  const double fx = x - x0, fy = y - y0;
  const auto g = [&](int r, int c) { return static_cast<double>(gray.at<unsigned char>(r, c)); };
  return (1 - fy) * ((1 - fx) * g(y0, x0) + fx * g(y0, x1)) + fy * ((1 - fx) * g(y1, x0) + fx * g(y1, x1));
}

/// True when the interior squares the target frame calls black (c + r even) are lighter on
/// average than the others at cam_T_target: the corner order is turned by 180°.
bool blackSquaresLighter(const cv::Mat& gray, const CalibrationPattern& b, const CameraModel& camera,
                         const Pose& cam_T_target) {
  double black = 0, white = 0;
  int nb = 0, nw = 0;
  for (int r = 0; r + 1 < b.rows; ++r) {
    for (int c = 0; c + 1 < b.cols; ++c) {
      const Eigen::Vector3d centre((c + 0.5) * b.square, (r + 0.5) * b.square, 0.0);
      const double g = greyAt(gray, camera.project(cam_T_target * centre));
      ((c + r) % 2 == 0 ? black : white) += g;
      ++((c + r) % 2 == 0 ? nb : nw);
    }
  }
  return nb > 0 && nw > 0 && black / nb > white / nw;
}

/// True when the camera is on the +z side of the target (it would see the back of the print).
bool seenFromBehind(const Pose& cam_T_target) {
  return cam_T_target.linear().col(2).dot(cam_T_target.translation()) < 0;
}

/// A chessboard's corners in the target frame's order (see the header comment) and their pose.
BoardDetection orientedChessboard(const cv::Mat& gray, const CalibrationPattern& b, const CameraModel& camera,
                                  std::vector<cv::Point2f> px) {
  const std::vector<Eigen::Vector3d> corners = boardCorners(b);
  std::vector<int> ids(px.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  BoardDetection d;
  d.observation = observationOf(px, ids, corners);
  Pose pose = estimateCamTMap(d.observation, camera);
  if (seenFromBehind(pose)) {  // mirrored order: reverse every row
    for (int r = 0; r < b.rows; ++r) std::reverse(px.begin() + r * b.cols, px.begin() + (r + 1) * b.cols);
    d.observation = observationOf(px, ids, corners);
    pose = estimateCamTMap(d.observation, camera);
  }
  if (blackSquaresLighter(gray, b, camera, pose)) {  // turned by 180°: reverse the whole order
    std::reverse(px.begin(), px.end());
    d.observation = observationOf(px, ids, corners);
    pose = estimateCamTMap(d.observation, camera);
  }
  d.cam_T_target = pose;
  return d;
}

/// True when the observed corners lie (nearly) on one line of the board: no pose from them.
bool onOneLine(const MapObservation& obs, double square) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : obs.map_p) mean += p.head<2>();
  mean /= static_cast<double>(obs.map_p.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& p : obs.map_p) C += (p.head<2>() - mean) * (p.head<2>() - mean).transpose();
  C /= static_cast<double>(obs.map_p.size());
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C).eigenvalues()(0);
  return smallest < square * square / 16;
}

}  // namespace

void requireOrientableBoard(const CalibrationPattern& board, const std::string& where) {
  if (board.kind != PatternKind::kChessboard || (board.cols + board.rows) % 2 == 1) return;
  throw InputError(where + ": a chessboard of " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
                   " inner corners looks the same turned by 180 degrees, so its views cannot agree on the board's "
                   "frame; use one whose cols + rows is odd (e.g. 9x6), or a ChArUco board");
}

std::vector<Eigen::Vector3d> boardCorners(const CalibrationPattern& b) {
  std::vector<Eigen::Vector3d> out;
  if (b.kind == PatternKind::kChessboard) {
    for (int r = 0; r < b.rows; ++r)
      for (int c = 0; c < b.cols; ++c) out.emplace_back(c * b.square, r * b.square, 0.0);
    return out;
  }
  const cv::Ptr<cv::aruco::CharucoBoard> board = b.charucoBoard();  // owns the corners read below
  for (const cv::Point3f& p : board->chessboardCorners) out.emplace_back(p.x, p.y, p.z);
  return out;
}

BoardDetection detectBoard(const cv::Mat& gray, const CalibrationPattern& board, const CameraModel& camera) {
  checkImage(gray, camera);
  CameraCalibrationOptions options;
  options.refine_charuco_corners = true;  // OpenCV 4.6's ChArUco corners alone are ~0.5 px off
  const ViewObservation view = detectPattern(gray, "", board, options);
  BoardDetection d;
  if (!view.usable) {
    d.rejection = view.rejection;
    return d;
  }
  if (static_cast<int>(view.image_points.size()) < kMinBoardCorners) {
    d.rejection = "only " + std::to_string(view.image_points.size()) + " board corners found; need " +
                  std::to_string(kMinBoardCorners);
    return d;
  }
  try {
    if (board.kind == PatternKind::kChessboard) {
      d = orientedChessboard(gray, board, camera, view.image_points);
    } else {
      d.observation = observationOf(view.image_points, view.ids, boardCorners(board));
      if (onOneLine(d.observation, board.square)) {
        d.rejection = "the " + std::to_string(view.ids.size()) + " board corners found lie on one line";
        return d;
      }
      d.cam_T_target = estimateCamTMap(d.observation, camera);
    }
  } catch (const Error& e) {
    d.cam_T_target.reset();
    d.rejection = std::string("no board pose: ") + e.what();
  }
  return d;
}

MapObservation projectBoard(const CalibrationPattern& board, const CameraModel& camera, const Pose& cam_T_target,
                            double margin_px) {
  MapObservation obs;
  obs.corners_per_id = 1;
  if (seenFromBehind(cam_T_target)) return obs;
  const std::vector<Eigen::Vector3d> corners = boardCorners(board);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector3d cam_p = cam_T_target * corners[i];
    // Stay well inside the field where the distortion polynomial is monotonic (as projectMap).
    if (cam_p.z() <= 1e-6 || std::hypot(cam_p.x() / cam_p.z(), cam_p.y() / cam_p.z()) > 1.5) continue;
    const Eigen::Vector2d q = camera.project(cam_p);
    if (q.x() < -0.5 + margin_px || q.x() > camera.width - 0.5 - margin_px || q.y() < -0.5 + margin_px ||
        q.y() > camera.height - 0.5 - margin_px) {
      continue;
    }
    obs.marker_ids.push_back(static_cast<int>(i));
    obs.map_p.push_back(corners[i]);
    obs.q_px.push_back(q);
  }
  return obs;
}

MapView predictBoardView(const CalibrationPattern& board, const CameraModel& camera, const Pose& cam_T_target,
                         const ViewCriteria& criteria) {
  // The centre of the corners (a chessboard's from corner 0, a ChArUco board's from its outer corner).
  const Eigen::Vector3d centre =
      board.kind == PatternKind::kChessboard
          ? Eigen::Vector3d((board.cols - 1) * board.square / 2, (board.rows - 1) * board.square / 2, 0.0)
          : Eigen::Vector3d(board.squares_x * board.square / 2, board.squares_y * board.square / 2, 0.0);
  MapView v;
  const Eigen::Vector3d to_cam = cam_T_target.inverse().translation() - centre;  // target frame
  v.distance = to_cam.norm();
  v.view_angle = v.distance > 0 ? std::acos(std::clamp(-to_cam.z() / v.distance, -1.0, 1.0)) : M_PI;
  const bool placed = v.distance >= criteria.min_distance && v.distance <= criteria.max_distance &&
                      v.view_angle <= criteria.max_view_angle;
  if (!placed) return v;  // the corners are projected only for a view that can be usable (planning draws many)
  v.markers_inside = static_cast<int>(projectBoard(board, camera, cam_T_target, criteria.margin_px).markers());
  v.usable = v.markers_inside == board.cornerCount();
  return v;
}

}  // namespace armcal
