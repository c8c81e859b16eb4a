// armcal/calibration/simulation_scene.hpp — what the simulator (and the simulated rig) photographs.
//
// A flat map without sheets is one printed sheet (simulationSheet: A4 when the map fits on it),
// rendered by renderPlanarTarget exactly as before 3-D maps existed. A 3-D map (sheets, markers
// placed by their pose) is a MarkerMapScene: one opaque, one-sided sheet per flat layout at its
// pose map_T_sheet, rendered by renderPlanarScene, so sheets facing away from the camera show blank
// and nearer sheets hide farther ones (armcal/markers/marker_map_scene.hpp). Either way the marker
// corners of the image are exactly MarkerMap::cornersInMap seen through the camera. A chessboard or
// ChArUco board (a CalibrationPattern) is its texture (sim/chessboard_texture.hpp,
// sim/charuco_texture.hpp) with a white margin of one square, in the board's target frame
// (calibration/board_observation.hpp), rendered by renderPlanarTarget.
//
//   armcal::SimulationScene scene(map);
//   cv::Mat img = scene.render(camera, cam_T_map, render_options);
#pragma once

#include <memory>
#include <optional>

#include "armcal/camera/calibration_pattern.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_scene.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal {

/// The rendered world of a simulation: a marker map as printed sheets. Immutable after construction.
class SimulationScene {
 public:
  /// Throws InputError for an invalid map.
  explicit SimulationScene(const MarkerMap& map);
  /// A board as the scene. Throws InputError for an invalid board.
  explicit SimulationScene(const CalibrationPattern& board);

  /// The image `camera` takes at cam_T_map (map or board target frame → camera frame). A 3-D map needs the default
  /// texture sampling (renderPlanarScene); a bad option throws InputError.
  cv::Mat render(const CameraModel& camera, const Pose& cam_T_map, const RenderOptions& options) const;

  /// True when the map is rendered as a scene of several sheets (a map with sheets).
  bool isScene() const { return scene_ != nullptr; }

 private:
  std::optional<MarkerMapTexture> sheet_;  // flat map without sheets
  std::unique_ptr<MarkerMapScene> scene_;  // map with sheets
  std::unique_ptr<PlanarTexture> board_;   // a chessboard or ChArUco board
};

}  // namespace armcal
