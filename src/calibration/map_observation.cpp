#include "armcal/calibration/map_observation.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"

namespace armcal {

namespace {
std::vector<cv::Point3d> toCv(const std::vector<Eigen::Vector3d>& p) {
  std::vector<cv::Point3d> out;
  for (const auto& v : p) out.emplace_back(v.x(), v.y(), v.z());
  return out;
}
std::vector<cv::Point2d> toCv(const std::vector<Eigen::Vector2d>& p) {
  std::vector<cv::Point2d> out;
  for (const auto& v : p) out.emplace_back(v.x(), v.y());
  return out;
}
// True when every point lies in the map frame's plane z = 0 (a flat map's corners).
bool inMapPlane(const std::vector<Eigen::Vector3d>& p) {
  return std::all_of(p.begin(), p.end(), [](const Eigen::Vector3d& v) { return v.z() == 0.0; });
}
}  // namespace

MapObservation observeMap(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera) {
  // The project's detector: downscaled candidate search, edge-line sub-pixel corners that honour
  // the lens distortion, duplicate ids resolved (armcal/markers/marker_detector.hpp).
  const MarkerDetections d = detectMapMarkers(image, map, camera);
  // Only the markers consistent with one map pose (estimateMapPose's inliers, as the pipeline's
  // poses stage keeps): a marker partly hidden by another sheet of a 3-D map, or mis-detected,
  // would otherwise bias the PnP start and the hand-eye initialisation. When no map pose can be
  // found every detected marker is kept (the fit's robust loss then decides).
  std::vector<MarkerDetection> in_map;
  for (const auto& m : d.markers)
    if (m.map_index >= 0) in_map.push_back(m);
  std::vector<int> used;
  if (!in_map.empty()) {
    try {
      used = estimateMapPose(in_map, map, camera).used_ids;
    } catch (const Error&) {
      used.clear();
    }
  }
  MapObservation obs;
  for (const auto& m : d.markers) {
    if (m.map_index < 0) continue;
    if (!used.empty() && std::find(used.begin(), used.end(), m.id) == used.end()) continue;
    const auto map_corners = map.cornersInMap(static_cast<std::size_t>(m.map_index));
    obs.marker_ids.push_back(m.id);
    for (int j = 0; j < 4; ++j) {
      obs.map_p.push_back(map_corners[j]);
      obs.q_px.push_back(m.corners_px[j]);
    }
  }
  return obs;
}

MapObservation observationOfUsedMarkers(const std::vector<MarkerDetection>& markers, const MarkerMap& map,
                                        const std::vector<int>& used_ids) {
  MapObservation obs;
  for (const auto& m : markers) {
    const int idx = map.indexOf(m.id);
    if (idx < 0 || std::find(used_ids.begin(), used_ids.end(), m.id) == used_ids.end()) continue;
    const auto map_corners = map.cornersInMap(static_cast<std::size_t>(idx));
    obs.marker_ids.push_back(m.id);
    for (int j = 0; j < 4; ++j) {
      obs.map_p.push_back(map_corners[j]);
      obs.q_px.push_back(m.corners_px[j]);
    }
  }
  return obs;
}

std::string identificationSkipReason(std::size_t markers_detected, const std::string& pose_error,
                                     std::size_t markers_used) {
  if (markers_detected == 0) return "no map marker in view";
  if (!pose_error.empty()) return "no map pose: " + pose_error;
  if (markers_used < 2) return "only 1 marker in view (need 2)";
  return {};
}

Pose estimateCamTMap(const MapObservation& obs, const CameraModel& camera) {
  if (obs.q_px.size() < 4) {
    throw NotFoundError("estimateCamTMap: need at least one marker (4 corners), got " +
                        std::to_string(obs.q_px.size()) + " corners");
  }
  const auto object = toCv(obs.map_p);
  auto image = toCv(obs.q_px);
  cv::Mat D = camera.distCoeffs();
  if (camera.lens == LensModel::kFisheye) {
    // OpenCV's solvePnP knows no fisheye: the corners undistorted by the camera's own inverse, seen
    // through the same K without distortion (the refinement then fits undistorted pixels).
    for (std::size_t i = 0; i < image.size(); ++i) {
      const Unprojection u = camera.unproject(obs.q_px[i]);
      if (!u.converged) {
        throw NotFoundError("estimateCamTMap: corner " + std::to_string(i) + " cannot be undistorted with this camera");
      }
      image[i] = {camera.fx * u.xy.x() + camera.cx, camera.fy * u.xy.y() + camera.cy};
    }
    D = cv::Mat();
  }
  cv::Mat rvec, tvec;
  // Corners in the map's plane z = 0 (a flat map): IPPE, exact for 4 or more coplanar points. Any
  // other corners (a 3-D map: several sheets, or one sheet off the map's plane, where OpenCV's IPPE
  // returns a wrong pose): SQPnP, the global minimum for points in general position or coplanar.
  const int method = inMapPlane(obs.map_p) ? cv::SOLVEPNP_IPPE : cv::SOLVEPNP_SQPNP;
  cv::solvePnP(object, image, camera.cameraMatrix(), D, rvec, tvec, false, method);
  cv::solvePnPRefineLM(object, image, camera.cameraMatrix(), D, rvec, tvec);
  return fromRvecTvec(cv::Vec3d(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)),
                      cv::Vec3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
}

double observationRms(const MapObservation& obs, const CameraModel& camera, const Pose& cam_T_map) {
  if (obs.q_px.empty()) return 0;
  double sum = 0;
  for (std::size_t i = 0; i < obs.q_px.size(); ++i) {
    sum += (camera.project(cam_T_map * obs.map_p[i]) - obs.q_px[i]).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(obs.q_px.size()));
}

MapObservation projectMap(const MarkerMap& map, const CameraModel& camera, const Pose& cam_T_map, double margin_px) {
  MapObservation obs;
  const Eigen::Vector3d map_p_cam = cam_T_map.inverse().translation();
  for (std::size_t m = 0; m < map.markers.size(); ++m) {
    // A marker printed on a face that looks away from the camera (a 3-D map) is not seen.
    const Pose map_T_marker = map.mapTMarker(m);
    if (map_T_marker.linear().col(2).dot(map_p_cam - map_T_marker.translation()) <= 0) continue;
    const auto corners = map.cornersInMap(m);
    std::array<Eigen::Vector2d, 4> px;
    bool inside = true;
    for (int j = 0; j < 4 && inside; ++j) {
      const Eigen::Vector3d cam_p = cam_T_map * corners[j];
      // Stay well inside the field where the distortion polynomial is monotonic.
      if (cam_p.z() <= 1e-6 || std::hypot(cam_p.x() / cam_p.z(), cam_p.y() / cam_p.z()) > 1.5) {
        inside = false;
        break;
      }
      px[j] = camera.project(cam_p);
      inside = px[j].x() >= -0.5 + margin_px && px[j].x() <= camera.width - 0.5 - margin_px &&
               px[j].y() >= -0.5 + margin_px && px[j].y() <= camera.height - 0.5 - margin_px;
    }
    if (!inside) continue;
    obs.marker_ids.push_back(map.markers[m].id);
    for (int j = 0; j < 4; ++j) {
      obs.map_p.push_back(corners[j]);
      obs.q_px.push_back(px[j]);
    }
  }
  return obs;
}

MapView predictMapView(const MarkerMap& map, const CameraModel& camera, const Pose& cam_T_map,
                       const ViewCriteria& criteria) {
  MapView v;
  const Pose map_T_cam = cam_T_map.inverse();
  const Eigen::Vector3d map_p_cam = map_T_cam.translation();
  v.distance = map_p_cam.norm();
  v.view_angle = v.distance > 0 ? std::acos(std::clamp(map_p_cam.z() / v.distance, -1.0, 1.0)) : M_PI;
  v.markers_inside = static_cast<int>(projectMap(map, camera, cam_T_map, criteria.margin_px).markers());
  const double need = criteria.min_marker_fraction * static_cast<double>(map.markers.size());
  v.usable = v.markers_inside >= std::max(1.0, std::ceil(need - 1e-9)) && v.distance >= criteria.min_distance &&
             v.distance <= criteria.max_distance && v.view_angle <= criteria.max_view_angle;
  return v;
}

}  // namespace armcal
