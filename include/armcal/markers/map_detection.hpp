// armcal/markers/map_detection.hpp — one image's markers of a map and the map pose from them.
//
// Every tool that looks at a map in an image does the same two steps: find the map's markers
// (marker_detector.hpp), then, when any were found, the camera's pose relative to the whole map
// (map_pose.hpp). A pose that does not converge is not an error of the image set — the image is
// kept, without a pose, with the reason. `armcal detect`, `armcal validate` and the Python
// `armcal.detect` all call detectMapWithPose, and `armcal detect --json` writes its result through
// report/detection_report.hpp (docs/formats/detections.md).
//
//   const armcal::MapDetection d = armcal::detectMapWithPose(gray, map, camera);
//   if (d.map_pose) use(d.map_pose->cam_T_map);
//   else if (!d.detections.markers.empty()) why(d.map_pose_error);
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// One image's markers of a map and, when any were found, the map pose.
struct MapDetection {
  MarkerDetections detections;      ///< The detector's result.
  std::optional<MapPose> map_pose;  ///< Empty without markers, or when the pose did not converge.
  std::string map_pose_error;       ///< Why there is no map pose although markers were found.

  /// "ok" (map pose), "map_not_found" (no marker of the map) or "no_map_pose".
  std::string status() const;
};

/// detectMapMarkers, then estimateMapPose when a marker was found; a NotConvergedError of the pose
/// is kept as map_pose_error. Other errors (bad options, an implausible map scale) propagate.
MapDetection detectMapWithPose(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera,
                               const MarkerDetectorOptions& detector = {}, const MapPoseOptions& pose = {},
                               const std::vector<MarkerHint>& hints = {});

}  // namespace armcal
