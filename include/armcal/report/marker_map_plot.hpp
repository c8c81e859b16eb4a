// armcal/report/marker_map_plot.hpp — a (3-D) marker map drawn in 3-D, with camera poses.
//
// Every marker's square outline and a short axis triad at its centre, and optionally the camera
// centres and orientations that saw it (a built map's views), through report/plot3d.hpp. The plot
// is drawn with the map's y axis up (a wall map stands upright; world = Rx(90°)·map), so a map
// printed on a wall looks like one.
//
//   armcal::plot::Figure f = armcal::markerMapFigure(map, map_T_cams, "built map");
//   f.writeSvg("map.svg", armcal::Overwrite::kRefuse);
#pragma once

#include <string>
#include <vector>

#include "armcal/core/transform.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/report/plot.hpp"

namespace armcal {

/// A 3-D figure of `map`'s markers and of the cameras at `map_T_cams` (may be empty), in metres.
plot::Figure markerMapFigure(const MarkerMap& map, const std::vector<Pose>& map_T_cams, const std::string& title);

}  // namespace armcal
