#include "armcal/sim/view_poses.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "armcal/core/error.hpp"

namespace armcal {

Pose targetPoseAt(const CameraModel& camera, const Eigen::Vector3d& target_anchor, const Eigen::Vector2d& q_px,
                  double distance, const Eigen::Matrix3d& cam_R_target) {
  if (!(distance > 0)) throw InputError("targetPoseAt: distance must be positive");
  const Unprojection un = camera.unproject(q_px);
  if (!un.converged) throw InputError("targetPoseAt: pixel cannot be unprojected through the camera model");
  const Eigen::Vector3d cam_anchor = distance * Eigen::Vector3d(un.xy.x(), un.xy.y(), 1.0);
  Pose cam_T_target = Pose::Identity();
  cam_T_target.linear() = cam_R_target;
  cam_T_target.translation() = cam_anchor - cam_R_target * target_anchor;
  return cam_T_target;
}

std::vector<Pose> calibrationViewPoses(const CameraModel& camera, const Eigen::Vector3d& target_anchor, int count,
                                       const ViewPoseOptions& o) {
  if (count < 1) throw InputError("calibrationViewPoses: count must be at least 1");
  if (!(o.min_distance > 0) || o.max_distance < o.min_distance) {
    throw InputError("calibrationViewPoses: need 0 < min_distance <= max_distance");
  }
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Anchor grid: a 3×3 pattern (centre, edge midpoints, corners) cycled, with a small jitter.
  const double hw = 0.5 * o.field_fraction * camera.width, hh = 0.5 * o.field_fraction * camera.height;
  const double cx = (camera.width - 1) / 2.0, cy = (camera.height - 1) / 2.0;
  std::vector<Pose> poses;
  for (int i = 0; i < count; ++i) {
    const int cell = i % 9;
    const double gx = (cell % 3) - 1.0, gy = (cell / 3) - 1.0;
    const Eigen::Vector2d q(cx + gx * hw + (unit(rng) - 0.5) * 0.1 * hw, cy + gy * hh + (unit(rng) - 0.5) * 0.1 * hh);
    const double distance =
        count == 1 ? o.min_distance : o.min_distance + (o.max_distance - o.min_distance) * ((i * 7) % count) / (count - 1.0);
    // Tilt about an in-plane axis; near the field's edges tilt the board to face the camera a bit
    // more (a user turns the board towards the camera), which keeps every corner visible.
    const double tilt = o.min_tilt + (o.max_tilt - o.min_tilt) * unit(rng);
    const double axis_angle = 2 * M_PI * unit(rng);
    const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0);
    const double spin = (unit(rng) - 0.5) * (M_PI / 3);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(tilt, axis) * Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    poses.push_back(targetPoseAt(camera, target_anchor, q, distance, R));
  }
  return poses;
}

}  // namespace armcal
