// armcal/sim/view_poses.hpp — choosing target poses for synthetic views.
//
// targetPoseAt places a target so that a chosen point of it (usually its centre) appears at a
// chosen pixel at a chosen distance, with a chosen orientation; calibrationViewPoses draws the kind
// of view set a careful user takes for calibration (tilted views spread over the whole field).
//
//   armcal::Pose cam_T_target = armcal::targetPoseAt(cam, board_centre, {300, 250}, 1.2,
//                                                    armcal::fromRollPitchYaw(0.3, -0.2, 0.1));
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/sim/planar_texture.hpp"

namespace armcal {

/// cam_T_target with rotation `cam_R_target` such that `target_anchor` (target frame, metres)
/// projects to `q_px` and lies `distance` metres from the camera along the optical axis (its z).
/// Throws InputError when q_px cannot be unprojected or distance ≤ 0.
Pose targetPoseAt(const CameraModel& camera, const Eigen::Vector3d& target_anchor, const Eigen::Vector2d& q_px,
                  double distance, const Eigen::Matrix3d& cam_R_target);

/// How to draw calibration views.
struct ViewPoseOptions {
  double min_distance = 1.0;  ///< Nearest anchor distance (along the optical axis), metres. Default 1.0.
  double max_distance = 1.5;  ///< Farthest anchor distance, metres. Default 1.5.
  double max_tilt = 0.70;     ///< Largest tilt of the target away from fronto-parallel, radians. Default 0.70 (40°).
  double min_tilt = 0.25;     ///< Smallest tilt, radians (tilted views constrain the focal length). Default 0.25.
  double field_fraction = 0.95;  ///< Aims are spread over this fraction of the image width/height. Default 0.95.
  std::uint64_t seed = 1;        ///< Random seed. Default 1.
};

/// `count` poses of a target whose printed sheet is `sheet` (target frame): the sheet's centre is
/// aimed at the cells of a 3×3 grid over the field (centre, edge midpoints, corners) in turn, at
/// distances spread evenly over [min, max], tilted by a random angle in [min_tilt, max_tilt] about
/// a random in-plane axis and turned by up to ±30° in-plane; each aim is pulled towards the image
/// centre until the whole sheet is inside the image (as a careful user keeps the board in view),
/// so the corners reach as close to the image edges as the board's size allows. Every pose faces
/// the camera. Deterministic for a given seed.
std::vector<Pose> calibrationViewPoses(const CameraModel& camera, const PlaneBounds& sheet, int count,
                                       const ViewPoseOptions& options = {});

}  // namespace armcal
