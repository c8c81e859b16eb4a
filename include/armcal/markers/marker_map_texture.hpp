// armcal/markers/marker_map_texture.hpp — a marker map as the renderer's PlanarTexture.
//
// MarkerMapTexture gives the exact printed reflectance of a map at every point of the map plane
// (z = 0 of the `map` frame): 0 (black ink) on a marker's black cells — its 1-cell border and its
// 0-bits — and 1 (white paper) on its 1-bits, between markers and on the sheet's margin. Edges are
// exact: cell (r, c) of a marker of side s and n data bits covers, in the marker frame,
// x ∈ [−s/2 + c·s/(n+2), −s/2 + (c+1)·s/(n+2)), y ∈ (s/2 − (r+1)·s/(n+2), s/2 − r·s/(n+2)],
// row 0 at the marker's top, which is what cv::aruco::drawMarker draws and what the map printer
// prints (armcal/markers/map_printer.hpp). The renderer (module sim) samples it, so rendered
// images carry exact ground truth: the marker corners are MarkerMap::cornersInMap.
//
//   armcal::MarkerMap map = armcal::markerMapPreset("paper_a");
//   armcal::MarkerMapTexture texture(map);           // sheet = map extent + 1 cell white margin
//   double r = texture.reflectance(0.0, 0.0);         // 1.0: between the markers
//   armcal::MarkerMapTexture a4(map, armcal::MarkerMapTexture::sheetBounds(0.210, 0.297));
#pragma once

#include <vector>

#include "armcal/markers/marker_map.hpp"
#include "armcal/sim/planar_texture.hpp"

namespace armcal {

/// The printed reflectance of a marker map (0 = black cell, 1 = white), analytic in the map plane.
/// Immutable after construction, so concurrent const calls are safe.
class MarkerMapTexture : public PlanarTexture {
 public:
  /// The sheet is the map's extent grown by `margin` metres on every side; margin < 0 means one
  /// bit cell of the largest marker (the minimal white quiet zone a detector needs).
  explicit MarkerMapTexture(const MarkerMap& map, double margin = -1.0);
  /// The sheet is the given rectangle of the map plane (e.g. an A4 sheet centred on the map).
  MarkerMapTexture(const MarkerMap& map, const PlaneBounds& sheet);

  /// A sheet of width × height metres centred on the origin of the map frame.
  static PlaneBounds sheetBounds(double width, double height);

  /// Reflectance at map-plane point (x, y), metres: 0 on black cells, 1 elsewhere on the sheet.
  double reflectance(double x, double y) const override;
  /// The sheet rectangle, metres (map frame).
  PlaneBounds bounds() const override { return sheet_; }

  /// Index into MarkerMap::markers of the marker whose square contains (x, y), or -1.
  int markerAt(double x, double y) const;

 private:
  struct Square {
    double cx, cy, cos_r, sin_r, half, cell;  // centre, rotation, half side, cell side (m)
    double min_x, min_y, max_x, max_y;        // axis-aligned bounds in the map frame
    int cells;                                // markerSize + 2
    std::vector<unsigned char> black;         // cells × cells, row-major, 1 = black
  };
  void build(const MarkerMap& map);
  std::vector<Square> squares_;
  PlaneBounds sheet_;
  // Uniform bucket grid over the markers' bounds: bucket (i, j) lists the squares overlapping it,
  // so a lookup tests O(1) squares however many markers the map has.
  double grid_x0_ = 0, grid_y0_ = 0, grid_inv_ = 1;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<std::vector<int>> buckets_;
};

}  // namespace armcal
