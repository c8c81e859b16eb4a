// SimulationScene: one printed sheet for a flat map, a scene of sheets for a 3-D map.
#include "armcal/calibration/simulation_scene.hpp"

#include "armcal/calibration/simulation.hpp"

namespace armcal {

SimulationScene::SimulationScene(const MarkerMap& map) {
  if (map.sheets.empty()) {
    sheet_.emplace(simulationSheet(map));
  } else {
    scene_ = std::make_unique<MarkerMapScene>(map);
  }
}

cv::Mat SimulationScene::render(const CameraModel& camera, const Pose& cam_T_map, const RenderOptions& options) const {
  if (scene_) return scene_->render(camera, cam_T_map, options);
  return renderPlanarTarget(camera, *sheet_, cam_T_map, options);
}

}  // namespace armcal
