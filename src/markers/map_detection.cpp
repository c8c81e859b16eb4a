#include "armcal/markers/map_detection.hpp"

#include "armcal/core/error.hpp"

namespace armcal {

std::string MapDetection::status() const {
  if (detections.markers.empty()) return "map_not_found";
  return map_pose ? "ok" : "no_map_pose";
}

MapDetection detectMapWithPose(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera,
                               const MarkerDetectorOptions& detector, const MapPoseOptions& pose,
                               const std::vector<MarkerHint>& hints) {
  MapDetection r;
  r.detections = detectMapMarkers(image, map, camera, detector, hints);
  if (r.detections.markers.empty()) return r;
  try {
    r.map_pose = estimateMapPose(r.detections.markers, map, camera, pose);
  } catch (const NotConvergedError& e) {
    r.map_pose_error = e.what();
  }
  return r;
}

}  // namespace armcal
