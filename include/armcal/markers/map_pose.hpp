// armcal/markers/map_pose.hpp — the camera's pose relative to a whole marker map.
//
// A single marker's pose is ambiguous and noisy (armcal/markers/marker_pose.hpp); the corners of all
// detected markers of a map, whose relative placement the map file states, fix `cam_T_map` much
// better. estimateMapPose
//  1. seeds the pose robustly: every detected marker's two IPPE candidates each imply a cam_T_map;
//     the candidate under which the most markers reproject within `outlier_threshold_px` wins
//     (a RANSAC over markers, exhaustive since maps are small);
//  2. refines it by Levenberg–Marquardt on the reprojection error of all inlier corners through the
//     full camera model (Ceres, Huber loss of scale `huber_px`, autodiff of `projectToPixel`);
//  3. re-checks every marker under the refined pose: a marker whose corner RMS exceeds
//     `outlier_threshold_px` (a mis-detected or moved marker) is rejected — with the reason — and
//     the pose is refined again without it.
// The result carries the 6×6 covariance of (rvec, tvec) of cam_T_map (Gauss–Newton, σ² estimated
// from the residuals), the camera position P_c = −Rᵀt and orientation Rᵀ in the map frame (paper
// eq. 14) as roll/pitch/yaw, the 3×3 covariance of P_c, and every corner's residual.
//
//   armcal::MarkerDetections d = armcal::detectMapMarkers(img, map, cam);
//   armcal::MapPose mp = armcal::estimateMapPose(d.markers, map, cam);
//   std::cout << "camera at " << mp.map_p_cam.transpose() << " m in the map frame, ±"
//             << mp.map_p_cam_covariance.diagonal().cwiseSqrt().transpose() << "\n";
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// Parameters of estimateMapPose.
struct MapPoseOptions {
  /// A marker whose corner RMS under the map pose exceeds this (px) is rejected. Default 2 px.
  double outlier_threshold_px = 2.0;
  /// Scale of the Huber loss on each corner's residual norm (px). Default 1 px.
  double huber_px = 1.0;
  /// Levenberg–Marquardt iteration limit. Default 50.
  int max_iterations = 50;
  /// Compute the covariance (a 6×6 inverse; cheap). Default true.
  bool compute_covariance = true;
  /// True when the options make sense; otherwise false with the reason in *error.
  bool IsValid(std::string* error) const;
};

/// One corner's reprojection residual under the map pose.
struct CornerResidual {
  int id = 0;                         ///< Marker id.
  int corner = 0;                     ///< Corner index 0..3 (conventions' order).
  Eigen::Vector2d residual_px{0, 0};  ///< Detected − projected, px.
  bool used = true;                   ///< False for corners of rejected markers.
};

/// A marker left out of the map pose, and why.
struct RejectedMarker {
  int id = 0;          ///< Marker id.
  double rms_px = 0;   ///< Its corner RMS under the final pose, px.
  std::string reason;  ///< Human-readable reason.
};

/// The camera's pose w.r.t. a marker map.
struct MapPose {
  Pose cam_T_map = Pose::Identity();  ///< Map frame → camera frame.
  /// Covariance of (rvec[3], tvec[3]) of cam_T_map (rad², m²; OpenCV's rotation-vector order).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d map_p_cam{0, 0, 0};  ///< Camera centre in the map frame, P_c = −Rᵀt, metres.
  Eigen::Matrix3d map_p_cam_covariance = Eigen::Matrix3d::Zero();  ///< Covariance of map_p_cam, m².
  Eigen::Vector3d map_rpy_cam{0, 0, 0};   ///< Roll, pitch, yaw of map_T_cam's rotation Rᵀ, radians.
  double sigma_px = 0;                    ///< Estimated corner noise σ from the residuals, px.
  double rms_px = 0;                      ///< RMS residual of the used corners, px.
  double max_px = 0;                      ///< Largest residual norm of the used corners, px.
  std::vector<int> used_ids;              ///< Markers the pose rests on, ascending.
  std::vector<RejectedMarker> rejected;   ///< Markers rejected as inconsistent.
  std::vector<CornerResidual> residuals;  ///< Every detected corner's residual (used or not).
  int iterations = 0;                     ///< LM iterations of the last refinement.
};

/// Estimates cam_T_map from the detected markers of `map`. Throws NotFoundError when `markers` is
/// empty, InputError when a detection's map_index does not belong to `map`, NotConvergedError
/// when the refinement fails.
MapPose estimateMapPose(const std::vector<MarkerDetection>& markers, const MarkerMap& map, const CameraModel& camera,
                        const MapPoseOptions& options = {});

}  // namespace armcal
