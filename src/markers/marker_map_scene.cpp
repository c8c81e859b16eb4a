// MarkerMapScene: a marker map's flat sheets as textures for the scene renderer.
#include "armcal/markers/marker_map_scene.hpp"

#include <algorithm>

namespace armcal {

MarkerMapScene::MarkerMapScene(const MarkerMap& map, double margin) {
  map.validate("marker map '" + map.name + "'");
  for (int k = -1; k < static_cast<int>(map.sheets.size()); ++k) {
    const MarkerMap sheet = map.sheetMap(k);
    if (sheet.markers.empty()) continue;
    double m = margin;
    if (m < 0) {
      for (const auto& p : sheet.markers) m = std::max(m, 0.3 * p.size);
    }
    textures_.push_back(std::make_unique<MarkerMapTexture>(sheet, m));
    map_T_sheet_.push_back(map.mapTSheet(k));
  }
}

std::vector<ScenePlane> MarkerMapScene::planes(const Pose& cam_T_map) const {
  std::vector<ScenePlane> out;
  for (std::size_t i = 0; i < textures_.size(); ++i)
    out.push_back({textures_[i].get(), cam_T_map * map_T_sheet_[i], false});
  return out;
}

cv::Mat MarkerMapScene::render(const CameraModel& camera, const Pose& cam_T_map, const RenderOptions& options) const {
  return renderPlanarScene(camera, planes(cam_T_map), options);
}

}  // namespace armcal
