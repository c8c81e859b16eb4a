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

namespace {

// True when the sheet's outline (sampled) projects inside the image, in front of the camera.
bool sheetInside(const CameraModel& cam, const PlaneBounds& b, const Pose& cam_T_target) {
  constexpr int kPerEdge = 8;
  for (int e = 0; e < 4; ++e) {
    for (int i = 0; i < kPerEdge; ++i) {
      const double s = static_cast<double>(i) / kPerEdge;
      Eigen::Vector3d p;
      switch (e) {
        case 0:
          p = {b.min_x + s * (b.max_x - b.min_x), b.min_y, 0};
          break;
        case 1:
          p = {b.max_x, b.min_y + s * (b.max_y - b.min_y), 0};
          break;
        case 2:
          p = {b.max_x - s * (b.max_x - b.min_x), b.max_y, 0};
          break;
        default:
          p = {b.min_x, b.max_y - s * (b.max_y - b.min_y), 0};
          break;
      }
      const Eigen::Vector3d c = cam_T_target * p;
      if (c.z() <= 0) return false;
      const Eigen::Vector2d q = cam.project(c);
      if (q.x() < 0 || q.y() < 0 || q.x() > cam.width - 1 || q.y() > cam.height - 1) return false;
    }
  }
  return true;
}

}  // namespace

std::vector<Pose> calibrationViewPoses(const CameraModel& camera, const PlaneBounds& sheet, int count,
                                       const ViewPoseOptions& o) {
  if (count < 1) throw InputError("calibrationViewPoses: count must be at least 1");
  if (!(o.min_distance > 0) || o.max_distance < o.min_distance) {
    throw InputError("calibrationViewPoses: need 0 < min_distance <= max_distance");
  }
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d anchor(0.5 * (sheet.min_x + sheet.max_x), 0.5 * (sheet.min_y + sheet.max_y), 0);
  const double hw = 0.5 * o.field_fraction * camera.width, hh = 0.5 * o.field_fraction * camera.height;
  const double cx = (camera.width - 1) / 2.0, cy = (camera.height - 1) / 2.0;
  std::vector<Pose> poses;
  for (int i = 0; i < count; ++i) {
    const int cell = i % 9;
    const double gx = (cell % 3) - 1.0, gy = (cell / 3) - 1.0;
    const double distance =
        count == 1 ? o.min_distance
                   : o.min_distance + (o.max_distance - o.min_distance) * ((i * 7) % count) / (count - 1.0);
    const double tilt = o.min_tilt + (o.max_tilt - o.min_tilt) * unit(rng);
    const double axis_angle = 2 * M_PI * unit(rng);
    const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0);
    const double spin = (unit(rng) - 0.5) * (M_PI / 3);
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(tilt, axis) * Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ())).toRotationMatrix();
    // Pull the aim towards the centre until the sheet fits; a sheet too big for the image at
    // this distance is placed at the centre.
    Pose pose = targetPoseAt(camera, anchor, {cx, cy}, distance, R);
    for (double shrink = 1.0; shrink > 0.0; shrink -= 0.02) {
      const Eigen::Vector2d q(cx + gx * hw * shrink, cy + gy * hh * shrink);
      const Pose p = targetPoseAt(camera, anchor, q, distance, R);
      if (sheetInside(camera, sheet, p)) {
        pose = p;
        break;
      }
    }
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace armcal
