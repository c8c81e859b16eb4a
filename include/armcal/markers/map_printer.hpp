// armcal/markers/map_printer.hpp — printable marker maps at exact physical size (PDF, SVG, PNG).
//
// A pose estimated from a marker map is only as good as the printed size of its markers: a map
// printed at 97 % ("fit to page") makes every distance 3 % short. The printer therefore draws each
// marker's bit cells as exact vector rectangles (no raster scaling) on a page of the real paper
// size — PDF and SVG in points (1/72 inch), PNG at a chosen DPI with its pHYs resolution set — and
// puts on the sheet what the user needs to check the print with a vernier: the map name and
// dictionary, each marker's id beside it, the nominal marker side and centre pitch as text, a
// scale bar and two rulers (mm ticks, cm labels) along the map's top and left sides, and the line
// "print at 100 % / actual size". Decorations keep a 2 mm white quiet zone around every marker and
// stay 5 mm inside the sheet's edges (where most printers cannot print); what does not fit is left
// out and reported in PrintLayout::warnings.
//
//   armcal::MarkerMap map = armcal::markerMapPreset("paper_a");
//   armcal::PrintOptions opts;                      // A4, orientation chosen to fit
//   armcal::PrintLayout layout = armcal::printMarkerMap(map, "paper_a.pdf", opts, armcal::Overwrite::kRefuse);
//   // layout.page_width == 0.210, layout.map_origin: where the map origin sits on the page
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// How to lay a map out on paper.
struct PrintOptions {
  /// Paper: "a4" or "letter" (portrait unless only landscape fits or gives a bigger margin),
  /// "a4-portrait", "a4-landscape", "letter-portrait", "letter-landscape", or "fit" (a page just
  /// big enough for the map, its decorations and margins).
  std::string paper = "a4";
  /// Resolution of PNG output, dots per inch (ignored for PDF and SVG, which are vectors).
  double dpi = 600;
  /// Draw the rulers, scale bar, labels and instructions (false: markers only).
  bool decorations = true;
  /// Returns an empty string when the options are valid, else what is wrong.
  std::string validate() const;
};

/// One decoration placed on the page (page frame: metres from the top-left corner, y down).
struct PrintItem {
  std::string kind;  ///< "ruler_h", "ruler_v", "scale_bar", "text", "id_label".
  std::string text;  ///< The text drawn (empty for rulers and bars).
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();  ///< Bounding box, metres.
  double length = 0;  ///< Scale bar length, metres (0 for other items).
};

/// Where everything went on the page.
struct PrintLayout {
  double page_width = 0, page_height = 0;  ///< Sheet size, metres.
  std::string paper;                       ///< "A4 portrait", "Letter landscape", "fit", ...
  /// Page position (metres from the top-left corner, y down) of the map origin; a map point
  /// map_p = (x, y) is printed at page (map_origin.x + x, map_origin.y − y).
  Eigen::Vector2d map_origin = Eigen::Vector2d::Zero();
  double min_margin = 0;              ///< Smallest distance from a marker to a sheet edge, metres.
  std::vector<PrintItem> items;       ///< Decorations drawn.
  std::vector<std::string> warnings;  ///< Decorations left out, margins below 5 mm.
};

/// Computes the layout without writing anything; throws InputError when the map does not fit the
/// paper or the options are invalid.
PrintLayout layoutMarkerMap(const MarkerMap& map, const PrintOptions& options);

/// Writes the printable map to `path`; the format follows the extension (.pdf, .svg, .png).
/// Written atomically; refuses to overwrite unless `policy` is kAllow.
PrintLayout printMarkerMap(const MarkerMap& map, const std::filesystem::path& path, const PrintOptions& options,
                           Overwrite policy);

}  // namespace armcal
