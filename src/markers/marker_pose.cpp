#include "armcal/markers/marker_pose.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "armcal/core/error.hpp"

namespace armcal {

std::array<Eigen::Vector3d, 4> markerCornersInMarker(double side_m) {
  const double h = side_m / 2;
  return {Eigen::Vector3d(-h, h, 0), Eigen::Vector3d(h, h, 0), Eigen::Vector3d(h, -h, 0), Eigen::Vector3d(-h, -h, 0)};
}

double reprojectionRms(const CameraModel& camera, const Pose& cam_T_object, const Eigen::Vector3d* object_p,
                       const Eigen::Vector2d* q_px, std::size_t n) {
  if (n == 0) return 0;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d cam_p = cam_T_object * object_p[i];
    if (cam_p.z() <= 0) return std::numeric_limits<double>::infinity();
    sum += (camera.project(cam_p) - q_px[i]).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(n));
}

SingleMarkerPose estimateSingleMarkerPose(const MarkerCorners& corners_px, double side_m, const CameraModel& camera,
                                          const MarkerPoseOptions& options) {
  if (!(side_m > 0)) {
    std::ostringstream m;
    m << "estimateSingleMarkerPose: marker side must be > 0 m, got " << side_m;
    throw InputError(m.str());
  }
  // IPPE on undistorted normalised coordinates with an identity camera: exact for any distortion.
  std::vector<cv::Point2d> xy(4);
  for (int i = 0; i < 4; ++i) {
    const Unprojection u = camera.unproject(corners_px[i]);
    if (!u.converged) {
      std::ostringstream m;
      m << "estimateSingleMarkerPose: corner " << i << " (" << corners_px[i].x() << ", " << corners_px[i].y()
        << ") px cannot be undistorted with this camera";
      throw InputError(m.str());
    }
    xy[i] = {u.xy.x(), u.xy.y()};
  }
  const auto obj = markerCornersInMarker(side_m);
  std::vector<cv::Point3d> object(4);
  for (int i = 0; i < 4; ++i) object[i] = {obj[i].x(), obj[i].y(), obj[i].z()};
  std::vector<cv::Mat> rvecs, tvecs;
  cv::solvePnPGeneric(object, xy, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE_SQUARE);
  SingleMarkerPose out;
  const std::size_t n = std::min<std::size_t>(2, rvecs.size());
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t src = k < n ? k : 0;
    out.cam_T_marker[k] = fromRvecTvec(cv::Vec3d(rvecs[src]), cv::Vec3d(tvecs[src]));
    out.reprojection_rms_px[k] = reprojectionRms(camera, out.cam_T_marker[k], obj.data(), corners_px.data(), 4);
  }
  if (out.reprojection_rms_px[1] < out.reprojection_rms_px[0]) {
    std::swap(out.cam_T_marker[0], out.cam_T_marker[1]);
    std::swap(out.reprojection_rms_px[0], out.reprojection_rms_px[1]);
  }
  out.ambiguous = out.reprojection_rms_px[1] < options.ambiguity_ratio * out.reprojection_rms_px[0] ||
                  out.reprojection_rms_px[1] < options.ambiguity_floor_px;
  return out;
}

}  // namespace armcal
