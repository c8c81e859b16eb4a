// armcal/report/validation_report.hpp — the map validation's tables and JSON (paper Tables 1–3).
//
// A MapValidation (markers/map_validation.hpp) is printed and written the same way by
// `armcal validate` and the validate stage of `armcal run`: Table 1 (the camera w.r.t. each
// marker), Table 2 (neighbour distances), Table 3 (the summary) as armcal::Table, and the
// whole result as the document armcal.validation (docs/formats/validation.md), which both write
// through validationJson.
//
//   const armcal::MapValidation v = armcal::validateMap(images, map, true_distance);
//   std::cout << armcal::validationSummaryTable(v).toText();
//   armcal::writeJsonAtomically("validation.json",
//                               armcal::validationJson(v, images, map.name, {"cam.yaml", "paper_a"}), policy);
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armcal/markers/map_validation.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// Version of the armcal.validation document (1: inputs, summaries and tables; 2: also every
/// marker row, every neighbour measurement and every image's detection and map pose — the
/// validate stage of `armcal run` writes it too, as stages/validate/validation.json).
inline constexpr int kValidationFormatVersion = 2;

/// Where a validation's inputs came from, as recorded in its document.
struct ValidationSources {
  std::string camera_file;  ///< The camera file the images were measured with.
  std::string map_source;   ///< The map file or preset name.
};

/// Table 1: camera w.r.t. each marker of every image (cm, deg), reprojection RMS, ambiguity.
Table validationMarkerTable(const MapValidation& v);
/// Table 2: every neighbour distance measured in every image against the map (cm, %).
Table validationNeighbourTable(const MapValidation& v);
/// Table 3: horizontal and vertical distance summaries and the map distance (cm, %).
Table validationSummaryTable(const MapValidation& v);
/// The CSV file names of Tables 1–3, in that order.
std::vector<std::string> validationCsvNames();

/// {"pairs", "mean_measured_m", "mean_true_m", "error_m", "percent_error", "mean_abs_error_m"}.
nlohmann::json distanceSummaryJson(const DistanceSummary& s);
/// {"horizontal": …, "vertical": …, "distance": {"images", "mean_map_distance_m",
/// "mean_marker_depth_m", "true_m" (null without a truth), "error_m", "percent_error"}}.
nlohmann::json validationSummaryJson(const MapValidation& v);
/// Every image's detection: {"image", "markers" (count), "foreign_ids" and, with a map pose,
/// "rms_px", "distance_m" (|map_p_cam|, m), "cam_T_map" (row-major 4×4, m)}.
nlohmann::json validationImagesJson(const std::vector<ValidationImage>& images);
/// The document armcal.validation, version kValidationFormatVersion: the sources, the map's name,
/// the image names and those without the map, every marker row (Table 1, m and rad) and neighbour
/// measurement (Table 2, m), every image's detection (validationImagesJson), the summaries
/// (validationSummaryJson) and Tables 1–3 (Table::toJson). `images` are the ones `v` was made from.
nlohmann::json validationJson(const MapValidation& v, const std::vector<ValidationImage>& images,
                              const std::string& map_name, const ValidationSources& sources);

}  // namespace armcal
