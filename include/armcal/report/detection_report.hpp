// armcal/report/detection_report.hpp — the armcal.detections file and console lines of map
// detections.
//
// One writer for what `armcal detect` (and `armcal validate`, which prints the same line per
// image) reports about each image: the console line (markers found, camera position and distance
// in the map frame, reprojection RMS, markers dropped or rejected, foreign ids) and the JSON of
// docs/formats/detections.md (format armcal.detections, version kDetectionsFormatVersion).
//
//   const armcal::MapDetection d = armcal::detectMapWithPose(gray, map, camera);
//   std::cout << armcal::mapDetectionText("img.png", d, map, armcal::DisplayUnits{}) << "\n";
//   armcal::DetectionsDocument doc{"cam.yaml", "paper_a", &map, "edges", 2.0, {{"img.png", d}}, {}};
//   armcal::writeJsonAtomically("det.json", armcal::detectionsJson(doc), armcal::Overwrite::kRefuse);
//   for (const armcal::DetectionRecord& im : armcal::readDetections("det.json").images) use(im.cam_T_map);
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "armcal/core/transform.hpp"
#include "armcal/markers/map_detection.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_pose.hpp"
#include "armcal/report/display_units.hpp"

namespace armcal {

/// Version of the armcal.detections format written here.
inline constexpr int kDetectionsFormatVersion = 1;

/// Everything an armcal.detections file holds.
struct DetectionsDocument {
  std::string camera_file;                                   ///< The camera file as given.
  std::string map_source;                                    ///< The map file or preset name as given.
  const MarkerMap* map = nullptr;                            ///< The map (name, dictionary, marker count); required.
  std::string refinement;                                    ///< Corner refinement used ("edges", "subpix", "none").
  double outlier_px = 0;                                     ///< The map pose's outlier threshold, px.
  std::vector<std::pair<std::string, MapDetection>> images;  ///< (file, result) in input order.
  std::vector<std::string> images_without_map;               ///< Files without a marker of the map.
};

/// The console text of one image: "FILE: n/N markers of map NAME, camera at (x, y, z) m in the
/// map frame, distance d m, reprojection RMS r px, max m px" (lengths in `units`, named), then one
/// indented line per marker rejected from the map pose, dropped detection and the ignored foreign
/// ids, each word-wrapped to kConsoleColumns. No final newline.
std::string mapDetectionText(const std::string& file, const MapDetection& d, const MarkerMap& map,
                             const DisplayUnits& units);

/// One entry of "images" (docs/formats/detections.md): status, search, markers with both IPPE
/// poses, dropped detections, foreign ids and cam_T_map (null without a pose).
nlohmann::json mapDetectionJson(const std::string& file, const MapDetection& d);

/// The whole armcal.detections document.
nlohmann::json detectionsJson(const DetectionsDocument& doc);

/// One image of an armcal.detections file as read back: what later steps compute with.
struct DetectionRecord {
  std::string file;    ///< The image, as given.
  std::string status;  ///< "ok", "map_not_found" or "no_map_pose" (MapDetection::status).
  /// Every detected marker of the map: id and corners (TL, TR, BR, BL), px, in the file's order
  /// (ascending id).
  std::vector<std::pair<int, MarkerCorners>> markers;
  std::vector<int> foreign_ids;   ///< Ids of the dictionary that are not in the map.
  std::optional<Pose> cam_T_map;  ///< The map pose (status "ok"): the row-major matrix bit for bit.
  std::vector<int> used_ids;      ///< Markers the map pose rests on, ascending (status "ok").
  std::string map_pose_error;     ///< Why there is no map pose although markers were found.
};

/// An armcal.detections file as read back.
struct DetectionsFile {
  std::string camera_file;                      ///< The camera file as given.
  std::string map_source;                       ///< The map file or preset name as given.
  std::vector<DetectionRecord> images;          ///< In the file's (input) order.
  std::vector<std::string> images_without_map;  ///< Files without a marker of the map.
};

/// Reads a file written from detectionsJson. Throws InputError naming the file and field when it is
/// not an armcal.detections document (version ≤ kDetectionsFormatVersion) or a field is missing or
/// malformed; a map pose whose matrix is not a rigid transform is refused.
DetectionsFile readDetections(const std::filesystem::path& file);

}  // namespace armcal
