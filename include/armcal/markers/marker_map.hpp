// armcal/markers/marker_map.hpp — a marker map: which ArUco markers are printed where.
//
// A map is a set of square ArUco markers of one dictionary. In the simplest map they are printed on
// one flat sheet: each marker is placed by its centre (x, y) in the map frame and an in-plane
// rotation ψ about the map's z axis, map_T_marker = Trans(x, y, 0)·Rz(ψ) (docs/conventions.md,
// "Markers"). A 3-D map (format version 2) also has *sheets*: flat layouts of markers, each with
// its own pose map_T_sheet (the faces of a box, a sheet on a wall), and markers placed alone by a
// full pose (a sheet of one marker at its origin). Then map_T_marker = map_T_sheet·Trans(x, y, 0)·
// Rz(ψ) with (x, y, ψ) in the sheet's frame. The map file format is docs/formats/marker_map.md; the
// paper's three maps are presets. Everything is in metres and radians once loaded, whatever
// `units:` the file declared.
//
// A marker of side s drawn from a dictionary of n×n data bits is an (n+2)×(n+2) grid of square
// cells of side s/(n+2): the outer ring of cells is black (the border), the inner n×n cells are
// the dictionary's bits (1 = white), row 0 at the top of the marker (marker +y), column 0 at its
// left (marker −x) — exactly what cv::aruco::drawMarker draws.
//
//   armcal::MarkerMap map = armcal::markerMapPreset("paper_a");  // 2x3, ids 14-19, 8 cm
//   auto corners = map.cornersInMap(0);  // 4 corners of the first marker, map frame, metres
//   for (const auto& n : armcal::markerNeighbours(map)) ...      // 14-15 vertical 9.45 cm, ...
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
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
  int id = 0;           ///< Marker id in the map's dictionary.
  double x = 0, y = 0;  ///< Centre in its sheet's frame (the map frame when sheet = -1), metres.
  double rotation = 0;  ///< In-plane rotation ψ about the sheet's z, radians (counter-clockwise).
  double size = 0;      ///< Side length of the black square, metres.
  int sheet = -1;       ///< Index into MarkerMap::sheets; -1: the map's own plane (z = 0 of `map`).
};

/// A flat sheet of a 3-D map: its markers' (x, y, rotation) are in the sheet's frame (x right, y up,
/// z out of the printed face, like the map frame of a flat map).
struct MarkerSheet {
  /// Sheet name, unique in the map; empty for a marker placed alone by its full pose (a sheet of
  /// that one marker at the sheet's origin, written back as the marker's pose).
  std::string name;
  Pose map_T_sheet = Pose::Identity();  ///< The sheet's pose in the map frame (metres).
};

/// A printed ArUco marker map.
struct MarkerMap {
  std::string name;                           ///< Map name (printed on the sheet).
  std::string dictionary_name;                ///< "DICT_6X6_250" or the custom dictionary file.
  cv::Ptr<cv::aruco::Dictionary> dictionary;  ///< The dictionary's bit patterns.
  std::vector<MarkerPlacement> markers;       ///< The markers, in file order.
  /// The sheets of a 3-D map (empty for a flat map: every marker on the map's plane).
  std::vector<MarkerSheet> sheets;
  /// Absolute path of a custom dictionary file; empty for an OpenCV predefined dictionary.
  std::filesystem::path dictionary_file;

  /// Index of marker `id` in `markers`, or -1 when the map has no such marker.
  int indexOf(int id) const;
  /// map_T_marker of markers[index] (through its sheet's pose).
  Pose mapTMarker(std::size_t index) const;
  /// map_T_sheet of sheet `sheet` (index into `sheets`); identity for -1 (the map's plane).
  Pose mapTSheet(int sheet) const;
  /// True when every marker lies in the map's plane z = 0 facing +z (a flat map: every sheet, if
  /// any, is a pose in that plane), so the map can be printed as one sheet.
  bool isFlat() const;
  /// The flat layout of one sheet as a map of its own (frame = the sheet's frame; -1: the markers
  /// on the map's plane). Same name suffixed by the sheet's, same dictionary; not validated.
  MarkerMap sheetMap(int sheet) const;
  /// The 4 corners of markers[index] in the map frame (conventions' corner order), metres.
  std::array<Eigen::Vector3d, 4> cornersInMap(std::size_t index) const;
  /// Throws InputError naming `where` for: no markers, duplicate ids, ids outside the dictionary,
  /// non-positive sizes, overlapping markers on one sheet, markers of different sheets whose
  /// centres coincide, sheet indices out of range, duplicate sheet names, non-rigid sheet poses.
  void validate(const std::string& where) const;

  /// Side of one bit cell of markers[index] (size / (markerSize + 2)), metres.
  double cellSize(std::size_t index) const;
  /// Axis-aligned bounding box of the marker squares of one sheet in that sheet's frame (-1: the
  /// markers on the map's plane; a flat map without sheets: all of them), metres; empty box when
  /// the sheet has no markers.
  Eigen::AlignedBox2d extent(int sheet = -1) const;
  /// Axis-aligned bounding box of every marker corner in the map frame, metres.
  Eigen::AlignedBox3d extent3d() const;
};

/// Two neighbouring markers of a map and the true distance between their centres — the truth the
/// paper's Table 2 compares its measured distances with.
struct MarkerNeighbour {
  int id_a = 0, id_b = 0;  ///< Marker ids; id_b is right of (horizontal) or below (vertical) id_a.
  bool horizontal = true;  ///< true: same row (|Δy| < half a side), false: same column.
  double dx = 0, dy = 0;   ///< map_p(b) − map_p(a), metres.
  double distance = 0;     ///< |map_p(b) − map_p(a)|, metres.
};

/// For every marker, its nearest neighbour to the right in the same row and its nearest neighbour
/// below in the same column of the same sheet (a row/column is "same" when the centres differ by
/// less than half a marker side across it; distances in the sheet's frame). Sorted horizontal
/// first, then by id_a.
std::vector<MarkerNeighbour> markerNeighbours(const MarkerMap& map);

/// Loads a map file (YAML, docs/formats/marker_map.md); errors name the file and the field.
/// A relative custom-dictionary path is resolved against the map file's directory. The map is
/// validated (MarkerMap::validate) before it is returned.
MarkerMap loadMarkerMap(const std::filesystem::path& path);

/// Parses a map from YAML text; `where` names it in errors and `base_dir` resolves a relative
/// custom-dictionary path.
MarkerMap parseMarkerMap(const std::string& yaml_text, const std::string& where, const std::filesystem::path& base_dir);

/// The map file text (format armcal.marker_map, metres/radians) that saveMarkerMap writes: version
/// 1 for a flat map without sheets (readable by older armcal), version 2 otherwise; a custom
/// dictionary is referenced relative to `out_dir` when possible.
std::string markerMapYaml(const MarkerMap& map, const std::filesystem::path& out_dir);

/// Writes a map file atomically (same format as loadMarkerMap reads).
void saveMarkerMap(const std::filesystem::path& path, const MarkerMap& map, Overwrite policy);

/// A cols × rows grid of markers of side `size` (m) with centre pitch (pitch_x, pitch_y) (m),
/// ids from `first_id`, map origin at the grid's centre. `column_major` numbers ids down each
/// column first (as the paper's map a: 14-15-16 down the first column).
MarkerMap makeGridMap(const std::string& name, const std::string& dictionary_name, int cols, int rows, int first_id,
                      double size, double pitch_x, double pitch_y, bool column_major);

/// Built-in maps: "paper_a" (2×3, ids 14–19, 8 cm, pitch 11.35 × 9.45 cm), "paper_b" (2×3, ids
/// 20–25, 8 cm, pitch 11.34 × 9.58 cm), "paper_c" (3×3, ids 1–9, 6 cm, pitch 7.18 × 6.86 cm).
MarkerMap markerMapPreset(const std::string& name);

/// Names of the built-in maps.
std::vector<std::string> markerMapPresetNames();

/// The map `name_or_path` names — the one resolution of "map file or preset" every command and
/// stage uses: the map file when a file exists at that path, otherwise the built-in map of that
/// name. Throws InputError "NAME: no such map file (and not a preset: paper_a, …)" when neither,
/// and the file's own errors (loadMarkerMap) for a bad file.
MarkerMap markerMapFileOrPreset(const std::string& name_or_path);

/// An OpenCV predefined dictionary by name ("DICT_6X6_250", ...) or a custom dictionary file in
/// OpenCV's YAML format (nmarkers, markersize, maxCorrectionBits, marker_0 ...). Throws
/// InputError for an unknown name, a missing file or a malformed field (named). See
/// armcal/markers/dictionary.hpp for the helpers around dictionaries.
cv::Ptr<cv::aruco::Dictionary> loadDictionary(const std::string& name_or_path);

}  // namespace armcal
