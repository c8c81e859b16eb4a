// markerMapFigure: markers and cameras of a map in 3-D (include/armcal/report/marker_map_plot.hpp).
#include "armcal/report/marker_map_plot.hpp"

#include <algorithm>

#include "armcal/report/plot3d.hpp"

namespace armcal {

plot::Figure markerMapFigure(const MarkerMap& map, const std::vector<Pose>& map_T_cams, const std::string& title) {
  Pose world_T_map = Pose::Identity();
  world_T_map.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  plot::Scene3d sc;
  double side = 0;
  for (std::size_t i = 0; i < map.markers.size(); ++i) {
    const auto c = map.cornersInMap(i);
    std::vector<Eigen::Vector3d> outline;
    for (int k = 0; k <= 4; ++k) outline.push_back(world_T_map * c[static_cast<std::size_t>(k % 4)]);
    sc.polyline(i == 0 ? "markers" : "", outline, plot::Style().withColor(plot::Color::hex(0x000000)).withWidth(1.6));
    sc.frame(world_T_map * map.mapTMarker(i), 0.4 * map.markers[i].size);
    side = std::max(side, map.markers[i].size);
  }
  if (!map_T_cams.empty()) {
    std::vector<Eigen::Vector3d> centres, tips;
    for (const Pose& T : map_T_cams) {
      centres.push_back(world_T_map * T.translation());
      tips.push_back(world_T_map * (T * Eigen::Vector3d(0, 0, 2 * side)));  // along the optical axis
    }
    sc.points("cameras", centres, plot::Style().withColor(plot::paletteColor(0)).withMarker(plot::Marker::kCircle, 5));
    sc.segments("", centres, tips, plot::Style().withColor(plot::paletteColor(0)).withWidth(0.8));
  }
  sc.frame(world_T_map, 2 * side);
  return sc.toFigure(title);
}

}  // namespace armcal
