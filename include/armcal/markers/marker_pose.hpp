// armcal/markers/marker_pose.hpp — the pose of one square marker, with both planar candidates.
//
// Four coplanar corners of a square do not always fix its pose: when the square is small in the
// image or seen nearly face-on, two poses — mirror images of each other about the line of sight —
// reproject the corners almost equally well (the planar ambiguity). Like AprilTag's
// `estimate_tag_pose`, armcal returns *both* candidates, best first, with their reprojection errors,
// and flags the marker as ambiguous when the second candidate explains the corners nearly as well.
// The candidates come from OpenCV's IPPE for squares (`cv::solvePnPGeneric` with
// `SOLVEPNP_IPPE_SQUARE`), computed on undistorted corners, so lens distortion is honoured.
//
// Corner order and marker frame are docs/conventions.md ("Markers"): corners 0..3 are top-left,
// top-right, bottom-right, bottom-left at (−s/2, s/2, 0), (s/2, s/2, 0), (s/2, −s/2, 0), (−s/2, −s/2, 0).
//
//   armcal::SingleMarkerPose p = armcal::estimateSingleMarkerPose(corners_px, 0.08, camera);
//   armcal::Pose cam_T_marker = p.cam_T_marker[0];        // the better candidate
//   Eigen::Vector3d marker_p_cam = cam_T_marker.inverse().translation();  // paper eq. 14, P_c = −Rᵀt
#pragma once

#include <Eigen/Core>
#include <array>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// Four marker corners in pixels, in the conventions' order (top-left, top-right, bottom-right,
/// bottom-left of the upright marker).
using MarkerCorners = std::array<Eigen::Vector2d, 4>;

/// The two IPPE pose candidates of one marker, best (lowest reprojection error) first.
struct SingleMarkerPose {
  std::array<Pose, 2> cam_T_marker;                 ///< Candidate poses cam_T_marker, best first.
  std::array<double, 2> reprojection_rms_px{0, 0};  ///< RMS corner reprojection error of each candidate, px.
  /// True when the second candidate is not clearly worse: its RMS error is below
  /// `ambiguity_ratio` × the first's, or below `ambiguity_floor_px` (both explain the corners
  /// within detection noise). Downstream code should then prefer a map pose.
  bool ambiguous = false;
};

/// Thresholds of the ambiguity flag.
struct MarkerPoseOptions {
  double ambiguity_ratio = 3.0;     ///< Flag when rms[1] < ratio·rms[0]. Default 3.
  double ambiguity_floor_px = 0.1;  ///< Flag when rms[1] < this many pixels. Default 0.1 px.
};

/// Both IPPE candidates of the pose of a square marker of side `side_m` metres whose corners
/// `corners_px` were detected in an image of `camera`. Throws InputError if side_m ≤ 0 or a corner
/// cannot be undistorted.
SingleMarkerPose estimateSingleMarkerPose(const MarkerCorners& corners_px, double side_m, const CameraModel& camera,
                                          const MarkerPoseOptions& options = {});

/// The marker-frame corner positions of a marker of side `side_m` (conventions' order), metres.
std::array<Eigen::Vector3d, 4> markerCornersInMarker(double side_m);

/// RMS reprojection error (px) of `object_p` (frame `object`) seen at `cam_T_object` against `q_px`.
double reprojectionRms(const CameraModel& camera, const Pose& cam_T_object, const Eigen::Vector3d* object_p,
                       const Eigen::Vector2d* q_px, std::size_t n);

}  // namespace armcal
