// armcal/calibration/map_observation.hpp — what one image tells the identification: marker corners.
//
// Identification fits pixels, not poses: every detected map corner is one 2-D observation q_px of
// a known map point map_p. `observeMap` runs the project's marker detector on an image and pairs
// each detected corner with its map position; `estimateCamTMap` gives the camera pose from all of
// them. `observationOfUsedMarkers` keeps only the markers a robust map pose (markers/map_pose.hpp)
// rests on — what `armcal identify` and the run's identify stage fit, with that pose as the
// input of the hand-eye initialisation. `predictMapView` answers the planning question
// "would the camera see the map from here?" without an image: how many markers project completely
// inside the image, at what distance and viewing angle.
//
//   armcal::MapObservation obs = armcal::observeMap(gray, map, camera);
//   if (obs.markers() >= 2) armcal::Pose cam_T_map = armcal::estimateCamTMap(obs, camera);
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// The target corners found in one image: a map's, in groups of 4 per marker (conventions' corner
/// order), or a board's (calibration/board_observation.hpp), one per corner id.
struct MapObservation {
  std::vector<int> marker_ids;         ///< Ids of the detected markers, or the board's corner ids (one per group).
  std::vector<Eigen::Vector3d> map_p;  ///< Corner positions in the target frame (map or board), metres.
  std::vector<Eigen::Vector2d> q_px;   ///< Detected corner pixels, parallel to map_p.
  /// Corners per id: 4 for a map's markers, 1 for a board's corners (the size of the groups a fit
  /// takes together, e.g. under one robust loss).
  std::size_t corners_per_id = 4;
  /// Number of ids observed: markers of a map, corners of a board.
  std::size_t markers() const { return marker_ids.size(); }
};

/// Detects the markers of `map` in an 8-bit image of `camera` with the project's detector
/// (detectMapMarkers, default options: edge-line sub-pixel corners) and pairs the corners with their
/// map positions, keeping the markers the map pose rests on (estimateMapPose's used_ids: a marker
/// partly hidden by another sheet, or mis-detected, is left out; all are kept when no map pose is
/// found). An image without the map gives an empty observation. Throws InputError when the
/// image is empty, not 8-bit or not the camera's size.
MapObservation observeMap(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera);

/// cam_T_map from all observed corners (PnP: IPPE when the corners are coplanar — a flat map, or
/// one sheet of a 3-D map —, SQPnP when they span several sheets; then Levenberg–Marquardt
/// refinement on every corner). Throws NotFoundError when fewer than 4 corners are given.
Pose estimateCamTMap(const MapObservation& obs, const CameraModel& camera);

/// The observation of the markers a map pose rests on (MapPose::used_ids): each marker of `map`
/// among `markers` whose id is used, in the order of `markers`, with its four corners in the map
/// frame and in the image. Markers the pose rejected as outliers are left out.
MapObservation observationOfUsedMarkers(const std::vector<MarkerDetection>& markers, const MarkerMap& map,
                                        const std::vector<int>& used_ids);

/// Why a sample cannot enter the identification, "" when it can: "no map marker in view" (none of
/// `markers_detected`), "no map pose: <pose_error>" (a non-empty `pose_error`), or "only 1 marker
/// in view (need 2)" (fewer than 2 markers used by the map pose).
std::string identificationSkipReason(std::size_t markers_detected, const std::string& pose_error,
                                     std::size_t markers_used);

/// RMS reprojection error (px) of the observation at cam_T_map.
double observationRms(const MapObservation& obs, const CameraModel& camera, const Pose& cam_T_map);

/// The exact corners of every marker seen at cam_T_map (projected with the camera model), markers
/// whose printed face looks toward the camera (a 3-D map's markers facing away are left out;
/// occlusion by other sheets is not modelled) and whose 4 corners lie in front of the camera and
/// inside the image shrunk by `margin_px`.
MapObservation projectMap(const MarkerMap& map, const CameraModel& camera, const Pose& cam_T_map, double margin_px = 0);

/// Requirements for a usable view of the map (simulation and pose planning).
struct ViewCriteria {
  double min_marker_fraction = 0.6;  ///< Share of the map's markers fully inside the image. Default 0.6.
  double margin_px = 20;             ///< Corners must be this far inside the image border. Default 20 px.
  double min_distance = 0.3;         ///< Camera–map-origin distance range, metres. Default 0.3–1.2 m.
  double max_distance = 1.2;
  double max_view_angle = 1.0;  ///< Largest angle between the line of sight and the map normal,
                                ///< radians. Default 1.0 rad (57°).
};

/// How the map appears from one camera pose.
struct MapView {
  int markers_inside = 0;  ///< Markers with all corners inside the image (with margin).
  double distance = 0;     ///< Distance camera centre → map origin, metres.
  double view_angle = 0;   ///< Angle between the map normal and the direction map → camera, radians.
  bool usable = false;     ///< All ViewCriteria met.
};

/// Predicts the view of `map` from cam_T_map against `criteria`.
MapView predictMapView(const MarkerMap& map, const CameraModel& camera, const Pose& cam_T_map,
                       const ViewCriteria& criteria);

}  // namespace armcal
