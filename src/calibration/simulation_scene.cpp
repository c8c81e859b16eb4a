// SimulationScene: one printed sheet for a flat map, a scene of sheets for a 3-D map.
#include "armcal/calibration/simulation_scene.hpp"

#include "armcal/calibration/simulation.hpp"
#include "armcal/sim/charuco_texture.hpp"
#include "armcal/sim/chessboard_texture.hpp"

namespace armcal {

SimulationScene::SimulationScene(const MarkerMap& map) {
  if (map.sheets.empty()) {
    sheet_.emplace(simulationSheet(map));
  } else {
    scene_ = std::make_unique<MarkerMapScene>(map);
  }
}

SimulationScene::SimulationScene(const CalibrationPattern& b) {
  b.validate("board");
  if (b.kind == PatternKind::kChessboard) {
    board_ = std::make_unique<ChessboardTexture>(b.cols, b.rows, b.square, b.square);
  } else {
    board_ = std::make_unique<CharucoTexture>(b.squares_x, b.squares_y, b.square, b.marker, b.dictionary, b.square);
  }
}

cv::Mat SimulationScene::render(const CameraModel& camera, const Pose& cam_T_map, const RenderOptions& options) const {
  if (scene_) return scene_->render(camera, cam_T_map, options);
  if (board_) return renderPlanarTarget(camera, *board_, cam_T_map, options);
  return renderPlanarTarget(camera, *sheet_, cam_T_map, options);
}

}  // namespace armcal
