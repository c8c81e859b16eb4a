// armcal/markers/map_validation.hpp — the paper's check of a calibration with a printed marker map.
//
// Section 3.2 of the paper validates the camera calibration with a marker map of known geometry:
//  - Table 1: for every marker, its centre in the camera frame (t = X_i, Y_i, Z_i) and the camera's
//    position P_c = −Rᵀt and orientation Rᵀ (roll, pitch, yaw) in that marker's frame (eq. 14);
//  - Table 2: the distance between the centres of horizontally and vertically neighbouring markers,
//    each measured from the two single-marker poses (|t_a − t_b|), against the map's truth;
//  - Table 3: averages of those distances, their error and % error, and the map-to-camera distance.
// A good calibration measures the printed distances to a fraction of a percent; a wrong focal
// length or distortion shows up as a scale error here even when reprojection errors look small.
//
// validateMap collects these numbers over any number of images; the CLI (`armcal validate`) prints
// them as tables and writes CSV and JSON (docs/formats/validation.md).
//
//   std::vector<armcal::ValidationImage> imgs = {{"img0.png", detections, map_pose}};
//   armcal::MapValidation v = armcal::validateMap(imgs, map);
//   std::cout << v.horizontal.mean_measured_m << " vs " << v.horizontal.mean_true_m << "\n";
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// One image's detections (and, if it could be estimated, its map pose).
struct ValidationImage {
  std::string name;                 ///< Image name used in the outputs.
  MarkerDetections detections;      ///< The map's markers found in it.
  std::optional<MapPose> map_pose;  ///< Its map pose, when estimated.
};

/// Table 1 row: the camera w.r.t. one marker in one image (paper eq. 14).
struct MarkerCameraPose {
  std::string image;                        ///< Image name.
  int id = 0;                               ///< Marker id.
  Eigen::Vector3d cam_p_marker{0, 0, 0};    ///< Marker centre in the camera frame (X_i, Y_i, Z_i), m.
  Eigen::Vector3d marker_p_cam{0, 0, 0};    ///< Camera centre in the marker frame, P_c = −Rᵀt, m.
  Eigen::Vector3d marker_rpy_cam{0, 0, 0};  ///< Roll, pitch, yaw of R_c = Rᵀ, radians.
  double reprojection_rms_px = 0;           ///< RMS corner error of the chosen IPPE candidate, px.
  bool ambiguous = false;                   ///< The marker's pose is ambiguous (marker_pose.hpp).
};

/// Table 2 entry: one neighbour pair in one image.
struct NeighbourMeasurement {
  std::string image;       ///< Image name.
  int id_a = 0, id_b = 0;  ///< The pair (as markerNeighbours lists it).
  bool horizontal = true;  ///< Same row (true) or same column (false).
  double measured_m = 0;   ///< |t_a − t_b| from the two single-marker poses, metres.
  double true_m = 0;       ///< The map's centre-to-centre distance, metres.
  double error_m = 0;      ///< measured − true, metres.
};

/// Table 3 column: averages over all pairs of one direction.
struct DistanceSummary {
  int pairs = 0;                ///< Number of measurements.
  double mean_measured_m = 0;   ///< Average measured distance, m.
  double mean_true_m = 0;       ///< Average true distance, m.
  double error_m = 0;           ///< mean_measured − mean_true, m.
  double percent_error = 0;     ///< 100·|error| / mean_true.
  double mean_abs_error_m = 0;  ///< Average of |measured − true| per pair, m.
};

/// The map-to-camera distance (Table 3's "Z-distance").
struct MapDistanceSummary {
  int images = 0;                  ///< Images with a map pose.
  double mean_marker_depth_m = 0;  ///< Average Z_i of all marker centres (the paper's measure), m.
  double mean_map_distance_m = 0;  ///< Average |map_p_cam| from the map poses, m.
  std::optional<double> true_m;    ///< The true distance, when given.
  double error_m = 0;              ///< mean_map_distance − true (0 without truth), m.
  double percent_error = 0;        ///< 100·|error| / true (0 without truth).
};

/// Everything the paper's validation reports, over a set of images.
struct MapValidation {
  std::vector<MarkerCameraPose> markers;         ///< Table 1 rows (every image, every marker).
  std::vector<NeighbourMeasurement> neighbours;  ///< Table 2 entries.
  DistanceSummary horizontal;                    ///< Table 3, horizontal.
  DistanceSummary vertical;                      ///< Table 3, vertical.
  MapDistanceSummary distance;                   ///< Table 3, map-to-camera distance.
};

/// Computes Tables 1–3 from the images' detections. `true_distance_m` (optional) is the measured
/// distance from the camera to the map's origin, for the distance error. Throws NotFoundError when
/// no image has any marker of the map.
MapValidation validateMap(const std::vector<ValidationImage>& images, const MarkerMap& map,
                          std::optional<double> true_distance_m = std::nullopt);

}  // namespace armcal
