// armcal/sim/render_truth.hpp — the ground truth of a rendered view, and its JSON file.
//
// For a render made by renderPlanarTarget(camera, texture, cam_T_target), the truth of every 3-D
// point of interest (chessboard corners, marker corners) is its exact pixel projection by the
// same camera model, q_px = camera.project(cam_T_target · target_p) (integer coordinates are pixel
// centres), and whether it is visible:
//   in_front  — z > 0 in the camera frame;
//   in_image  — q_px inside the image area [−0.5, width − 0.5] × [−0.5, height − 0.5];
//   facing    — the camera sees the printed face: it is on the −z side of the plane for a
//               chessboard `target` frame and OpenCV 4.6's ChArUco frame (z into the board,
//               docs/conventions.md), on the +z side for map/marker frames (PrintedFace::kPositiveZ);
//   unfolded  — the distortion model is one-to-one there (unproject(q_px) gives the point back),
//               so the renderer drew it where q_px says;
//   visible   — all four.
// The JSON file (docs/formats/render_truth.md, format "armcal.render_truth", version 2) carries the
// camera, the pose, the render options and every point.
//
//   armcal::RenderTruth truth = armcal::computeRenderTruth(cam, cam_T_target, board.corners());
//   truth.image_file = "view_000.png";
//   armcal::writeRenderTruth("view_000.json", truth, armcal::Overwrite::kRefuse);
//   armcal::RenderTruth back = armcal::readRenderTruth("view_000.json");
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal {

/// Which side of its plane a target is printed on, in the target's own frame.
enum class PrintedFace {
  kNegativeZ,  ///< The printed face looks toward −z: chessboard `target` frame, OpenCV 4.6 ChArUco frame.
  kPositiveZ,  ///< The printed face looks toward +z: `map` and `marker` frames (z toward the viewer).
};

/// Truth of one 3-D point in one rendered view.
struct PointTruth {
  int id = 0;                         ///< Caller's id (corner index, marker id·4 + corner, ...).
  Eigen::Vector3d target_p{0, 0, 0};  ///< The point in the target frame, metres.
  Eigen::Vector3d cam_p{0, 0, 0};     ///< The point in the camera frame, metres.
  Eigen::Vector2d q_px{0, 0};         ///< Exact pixel projection (meaningful when in_front).
  bool in_front = false;              ///< cam_p.z > 0.
  bool in_image = false;              ///< q_px within [−0.5, w − 0.5] × [−0.5, h − 0.5].
  bool facing = false;                ///< The printed face is toward the camera.
  bool unfolded = false;              ///< The distortion is one-to-one at q_px.
  bool visible = false;               ///< in_front && in_image && facing && unfolded.
};

/// Truth of one rendered view.
struct RenderTruth {
  CameraModel camera;                                ///< The camera that rendered it.
  Pose cam_T_target = Pose::Identity();              ///< Target pose in the camera frame.
  RenderOptions options;                             ///< The render options used.
  std::string image_file;                            ///< The image this truth belongs to (file name as written).
  nlohmann::json target = nlohmann::json::object();  ///< Free description of the target (kind, size, ...).
  std::vector<PointTruth> points;                    ///< The requested points, in request order.
};

/// Projects `target_p` (target frame, metres) through `camera` at `cam_T_target`; ids are the
/// indices unless `ids` is given (same length). `face` tells which side is printed (for `facing`).
RenderTruth computeRenderTruth(const CameraModel& camera, const Pose& cam_T_target,
                               const std::vector<Eigen::Vector3d>& target_p, const std::vector<int>& ids = {},
                               PrintedFace face = PrintedFace::kNegativeZ);

/// The truth as a JSON document (format "armcal.render_truth", version 2).
nlohmann::json renderTruthJson(const RenderTruth& truth);

/// Writes renderTruthJson(truth) atomically.
void writeRenderTruth(const std::filesystem::path& path, const RenderTruth& truth, Overwrite policy);

/// Reads a truth file written by writeRenderTruth; throws InputError naming the file and field.
RenderTruth readRenderTruth(const std::filesystem::path& path);

}  // namespace armcal
