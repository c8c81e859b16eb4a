// armcal/markers/free_markers.hpp — every marker of a dictionary in an image, without a map.
//
// Before a map exists (to build one, armcal/markers/map_builder.hpp; or to look at markers stuck
// anywhere) the only knowledge is the dictionary and the printed side of each marker. detectFreeMarkers
// finds every marker of the dictionary, refines its corners like detectMapMarkers (OpenCV's
// candidate search on a downscaled image, then the edge-line refinement at full resolution through
// the camera model), and gives each marker whose side is known both IPPE pose candidates with their
// reprojection errors and the camera's position in the marker's frame for each (the paper's Table 1,
// P_c = −Rᵀt, eq. 14). Nothing decides between the two candidates of one marker here; a map does
// (map_pose.hpp), or several views do (the map builder).
//
// The same id seen twice in one image cannot be told apart without a map: every copy is dropped
// and reported in `rejected` with the reason.
//
//   armcal::MarkerSizes sizes{0.08, {{7, 0.05}}};   // 8 cm, id 7 is 5 cm
//   armcal::FreeMarkerDetections d =
//       armcal::detectFreeMarkers(img, *armcal::loadDictionary("DICT_6X6_250"), sizes, camera);
//   for (const auto& m : d.markers) std::cout << m.id << " at " << m.marker_p_cam[0].transpose() << "\n";
//   nlohmann::json j = armcal::freeMarkerDetectionsJson(d);   // docs/formats/markers.md
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/aruco.hpp>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_pose.hpp"

namespace armcal {

/// The printed side of each marker id: `per_id` where listed, otherwise `default_side` (0: unknown).
struct MarkerSizes {
  double default_side = 0;       ///< Side of every marker not in per_id, metres; 0 = unknown.
  std::map<int, double> per_id;  ///< Sides of particular ids, metres.
  /// The side of `id` (metres), 0 when unknown.
  double sideOf(int id) const;
  /// True when every side given is finite and in (0, 10] m; otherwise false with the reason.
  bool IsValid(std::string* error) const;
  /// Sizes from a default side (m, 0 = none) and a list "ID=SIDE,ID=SIDE" (metres); throws
  /// InputError naming `what` for a malformed list, invalid sides, or no side at all.
  static MarkerSizes parse(double default_side, const std::string& per_id_list, const std::string& what);
};

/// One marker found without a map.
struct FreeMarker {
  int id = 0;                ///< Marker id in the dictionary.
  MarkerCorners corners_px;  ///< Corners, px (conventions' order).
  double edge_rms_px = -1;   ///< RMS of the edge samples from their lines (−1: not refined by edges).
  double side = 0;           ///< Printed side used for the pose, metres; 0 = unknown (no pose).
  bool has_pose = false;     ///< True when the side is known: `pose` and `marker_p_cam` are set.
  SingleMarkerPose pose;     ///< Both IPPE candidates of cam_T_marker, best first.
  /// The camera centre in the marker frame for each candidate (P_c = −Rᵀt), metres.
  std::array<Eigen::Vector3d, 2> marker_p_cam{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

/// Every marker found in one image.
struct FreeMarkerDetections {
  std::vector<FreeMarker> markers;          ///< Sorted by id; each id at most once.
  std::vector<RejectedDetection> rejected;  ///< Copies of ids seen more than once, with the reason.
  int downscale = 1;                        ///< Downscale factor of the candidate search.
};

/// Finds every marker of `dictionary` in `image` (8-bit grey or BGR of the camera's size). Throws
/// InputError for an empty, non-8-bit or wrongly sized image, invalid options or invalid sizes.
/// Finding nothing is not an error (the result is empty).
FreeMarkerDetections detectFreeMarkers(const cv::Mat& image, const cv::aruco::Dictionary& dictionary,
                                       const MarkerSizes& sizes, const CameraModel& camera,
                                       const MarkerDetectorOptions& options = {});

/// The JSON of one image's result (an element of `images` in docs/formats/markers.md).
nlohmann::json freeMarkerDetectionsJson(const FreeMarkerDetections& detections);

}  // namespace armcal
