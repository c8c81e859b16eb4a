// armcal/markers/marker_map.hpp — a marker map: which ArUco markers are printed where.
//
// A map is a set of square ArUco markers of one dictionary placed on a flat sheet. Each marker is
// placed by its centre (x, y) in the map frame and an in-plane rotation ψ about the map's z axis:
// map_T_marker = Trans(x, y, 0)·Rz(ψ) (docs/conventions.md, "Markers"). The map file format is
// docs/formats/marker_map.md; the paper's three maps are presets.
//
//   armcal::MarkerMap map = armcal::markerMapPreset("paper_a");  // 2x3, ids 14-19, 8 cm
//   auto corners = map.cornersInMap(0);  // 4 corners of the first marker, map frame, metres
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <opencv2/aruco.hpp>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// One marker of a map.
struct MarkerPlacement {
  int id = 0;            ///< Marker id in the map's dictionary.
  double x = 0, y = 0;   ///< Centre in the map frame, metres.
  double rotation = 0;   ///< In-plane rotation ψ about map z, radians (counter-clockwise).
  double size = 0;       ///< Side length of the black square, metres.
};

/// A printed ArUco marker map.
struct MarkerMap {
  std::string name;                            ///< Map name (printed on the sheet).
  std::string dictionary_name;                 ///< "DICT_6X6_250" or the custom dictionary file.
  cv::Ptr<cv::aruco::Dictionary> dictionary;   ///< The dictionary's bit patterns.
  std::vector<MarkerPlacement> markers;        ///< The markers, in file order.

  /// Index of marker `id` in `markers`, or -1 when the map has no such marker.
  int indexOf(int id) const;
  /// map_T_marker of markers[index].
  Pose mapTMarker(std::size_t index) const;
  /// The 4 corners of markers[index] in the map frame (conventions' corner order), metres.
  std::array<Eigen::Vector3d, 4> cornersInMap(std::size_t index) const;
  /// Throws InputError naming `where` for: no markers, duplicate ids, ids outside the dictionary,
  /// non-positive sizes, overlapping markers.
  void validate(const std::string& where) const;
};

/// Loads a map file (YAML, docs/formats/marker_map.md); errors name the file and the field.
MarkerMap loadMarkerMap(const std::filesystem::path& path);

/// Writes a map file atomically (same format as loadMarkerMap reads).
void saveMarkerMap(const std::filesystem::path& path, const MarkerMap& map, Overwrite policy);

/// A cols × rows grid of markers of side `size` (m) with centre pitch (pitch_x, pitch_y) (m),
/// ids from `first_id`, map origin at the grid's centre. `column_major` numbers ids down each
/// column first (as the paper's map a: 14-15-16 down the first column).
MarkerMap makeGridMap(const std::string& name, const std::string& dictionary_name, int cols, int rows,
                      int first_id, double size, double pitch_x, double pitch_y, bool column_major);

/// Built-in maps: "paper_a" (2×3, ids 14–19, 8 cm, pitch 11.35 × 9.45 cm), "paper_b" (2×3, ids
/// 20–25, 8 cm, pitch 11.34 × 9.58 cm), "paper_c" (3×3, ids 1–9, 6 cm, pitch 7.18 × 6.86 cm).
MarkerMap markerMapPreset(const std::string& name);

/// Names of the built-in maps.
std::vector<std::string> markerMapPresetNames();

/// An OpenCV predefined dictionary by name ("DICT_6X6_250", ...) or a custom dictionary file in
/// OpenCV's YAML format (nmarkers, markersize, maxCorrectionBits, marker_0 ...).
cv::Ptr<cv::aruco::Dictionary> loadDictionary(const std::string& name_or_path);

}  // namespace armcal
