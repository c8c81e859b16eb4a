// armcal/markers/marker_map_scene.hpp — a (3-D) marker map as a scene of flat sheets to render.
//
// A 3-D map (armcal/markers/marker_map.hpp) is a set of flat sheets, each with its pose in the map
// frame: the markers on the map's own plane, each named sheet, each marker placed alone by its
// pose. MarkerMapScene makes one MarkerMapTexture per sheet (its markers in the sheet's frame, a
// white margin around them) and hands them to the renderer's scene (armcal/sim/renderer.hpp,
// renderPlanarScene) at cam_T_sheet = cam_T_map · map_T_sheet, so sheets occlude each other as
// in a photograph of the real arrangement. Sheets are one-sided: seen from behind (the inside of
// a box's face) a sheet is blank and opaque. The marker corners of the render are exactly
// MarkerMap::cornersInMap, so the images carry exact ground truth.
//
//   armcal::MarkerMap map = armcal::loadMarkerMap("box_and_wall.yaml");
//   armcal::MarkerMapScene scene(map);
//   cv::Mat img = scene.render(armcal::paperBaslerCamera(), cam_T_map, render_options);
#pragma once

#include <memory>
#include <vector>

#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal {

/// The flat sheets of a marker map, textured, with their poses. Immutable after construction.
class MarkerMapScene {
 public:
  /// One texture per sheet with markers; each sheet's rectangle is its markers' extent grown by
  /// `margin` metres (< 0: 0.3 × the side of its largest marker — a quiet zone as printed sheets
  /// have; with only one cell of white OpenCV's candidate filter keeps the sheet's outline instead
  /// of a lone marker's border). Throws InputError for an invalid map.
  explicit MarkerMapScene(const MarkerMap& map, double margin = -1.0);

  /// The scene's planes seen from a camera at cam_T_map (valid while this object lives).
  std::vector<ScenePlane> planes(const Pose& cam_T_map) const;

  /// Renders the map seen by `camera` at cam_T_map (renderPlanarScene).
  cv::Mat render(const CameraModel& camera, const Pose& cam_T_map, const RenderOptions& options = {}) const;

  /// Number of sheets (textures) in the scene.
  std::size_t size() const { return textures_.size(); }

 private:
  std::vector<std::unique_ptr<MarkerMapTexture>> textures_;
  std::vector<Pose> map_T_sheet_;
};

}  // namespace armcal
