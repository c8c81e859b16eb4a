// armcal/markers/map_builder.hpp — a 3-D marker map from photographs of markers placed by hand.
//
// Markers stuck on a box, a wall, a robot's links: each marker's printed side is known, its pose is
// not. buildMarkerMap estimates every marker's pose map_T_marker from images taken by a calibrated
// camera (detections without a map, armcal/markers/free_markers.hpp), as MarkerMapper does
// (Muñoz-Salinas et al. 2018), rather than chaining single-marker poses (which accumulates error):
//  1. **Graph.** Markers seen together in an image are connected; markers not connected to the
//     reference marker (the gauge: `reference_id`, default the marker seen in most images) are
//     reported as disconnected and left out, as are images that see none of the rest.
//     A marker seen more than `max_view_angle_deg` off its normal is not used in that image.
//  2. **Initialisation** from single-marker poses, with the planar ambiguity resolved across views:
//     starting from the reference marker (map_T_marker = identity), an image is posed from the
//     markers already placed (estimateMapPose on them: both IPPE candidates of each seed the pose,
//     the most consistent wins), and a marker not yet placed gets, of the two IPPE candidates it
//     has in each posed image, the one that reprojects its corners best over *all* posed images
//     that see it. This alternates until nothing more can be placed.
//  3. **Bundle adjustment** (Ceres, Levenberg–Marquardt, Schur elimination of the camera poses)
//     of the reprojection error of every marker corner in every image through the full camera
//     model, with a Huber loss of scale `huber_px`: unknowns are every image's cam_T_map and every
//     marker's map_T_marker, the reference marker fixed (it defines the map frame), the scale fixed
//     by the known marker sides. With `rigid_sheets`, markers printed on one sheet of that layout
//     share one unknown sheet pose (their placement on the sheet is taken as printed). Markers
//     whose corner RMS stays above `outlier_px` in an image are dropped from that image and the
//     adjustment is repeated; a marker left without any observation is left out of the map.
//  4. **Uncertainty**: the covariance of every marker pose from the Gauss–Newton normal equations
//     (the camera poses eliminated by their Schur complement, σ² from the residuals), reported
//     as the position σ (m) and the orientation σ (rad, the RMS of the rotation error's axes).
//
//   std::vector<armcal::MapBuildView> views;   // one per image: its file name and its detections
//   armcal::MapBuildResult r = armcal::buildMarkerMap(views, camera, "DICT_6X6_250");
//   armcal::saveMarkerMap("built.yaml", r.map, armcal::Overwrite::kRefuse);
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/markers/free_markers.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// One image's input to the map builder.
struct MapBuildView {
  std::string image;                ///< Image name (used in messages and the report).
  FreeMarkerDetections detections;  ///< Its markers (only those with a known side are used).
};

/// Parameters of buildMarkerMap.
struct MapBuildOptions {
  /// The marker that defines the map frame (map_T_marker = identity); -1: the one seen in most images.
  int reference_id = -1;
  /// Huber loss scale on each corner's residual norm, px. Default 1 px.
  double huber_px = 1.0;
  /// A marker whose corner RMS in an image exceeds this (px) after the adjustment is dropped from
  /// that image and the adjustment repeated. Default 3 px.
  double outlier_px = 3.0;
  /// A marker seen more than this from its normal (the angle between its z axis and the line of
  /// sight, degrees) is not used in that image: foreshortened below cos 80° ≈ 1/6 of its side, its
  /// corners are found poorly (about 1 px off at 83° in renders, within 0.05 px up to 80°), yet
  /// within `outlier_px`, and they bend the map. 90 uses every view. Default 80.
  double max_view_angle_deg = 80.0;
  /// Levenberg–Marquardt iteration limit per adjustment. Default 100.
  int max_iterations = 100;
  /// Optional layout of sheets (a map file's sheets): the markers of each of its sheets keep their
  /// printed placement and share one unknown sheet pose. Markers not on a named sheet of it (not
  /// listed, or placed alone by their pose) stay free.
  std::optional<MarkerMap> rigid_sheets;
  /// Threads for Ceres. Default 1.
  int threads = 1;
  /// True when the options make sense; otherwise false with the reason in *error.
  bool IsValid(std::string* error) const;
};

/// One built marker.
struct BuiltMarker {
  int id = 0;                               ///< Marker id.
  double side = 0;                          ///< Its printed side, metres.
  Pose map_T_marker = Pose::Identity();     ///< Its estimated pose.
  int views = 0;                            ///< Images whose corners of it entered the adjustment.
  double rms_px = 0;                        ///< RMS corner residual over those images, px.
  Eigen::Vector3d position_sigma{0, 0, 0};  ///< σ of the centre along map x, y, z, metres.
  double orientation_sigma = 0;             ///< σ of its orientation, radians (RMS over the 3 axes).
  bool reference = false;                   ///< True for the gauge marker (σ = 0 by definition).
  std::string sheet;                        ///< Name of its rigid sheet, empty when free.
};

/// One image's outcome.
struct BuiltView {
  std::string image;                  ///< Image name.
  bool used = false;                  ///< False when it saw no connected marker (or could not be posed).
  Pose cam_T_map = Pose::Identity();  ///< Its estimated camera pose (when used).
  int markers = 0;                    ///< Markers of it in the adjustment.
  double rms_px = 0;                  ///< RMS corner residual, px.
  std::vector<int> dropped_ids;       ///< Markers dropped from this image as outliers.
  std::vector<int> oblique_ids;       ///< Markers seen more than max_view_angle_deg off their normal (not used).
};

/// The built map and how well it is determined.
struct MapBuildResult {
  MarkerMap map;                      ///< Every placed marker (free markers each a sheet of their own).
  std::vector<BuiltMarker> markers;   ///< Per marker, ascending id.
  std::vector<BuiltView> views;       ///< Per input image, in input order.
  int reference_id = 0;               ///< The gauge marker.
  std::vector<int> disconnected_ids;  ///< Markers never connected to the reference marker (left out).
  std::vector<int> single_view_ids;   ///< Placed markers seen in only one image (poorly determined).
  /// Markers seen but left out of the map because no observation of them could be used: every one
  /// was an outlier, or too oblique (max_view_angle_deg).
  std::vector<int> unused_ids;
  std::vector<std::string> warnings;           ///< Human-readable warnings (disconnected, single views, ...).
  double rms_px = 0;                           ///< RMS corner residual over all used corners, px.
  double sigma_px = 0;                         ///< Corner noise σ estimated from the residuals, px.
  int iterations = 0;                          ///< LM iterations, summed over the adjustments.
  double init_seconds = 0, solve_seconds = 0;  ///< Time spent in initialisation and adjustment.
};

/// Builds a marker map from `views` seen by `camera`; the map is named `name` and uses dictionary
/// `dictionary_name`. Throws InputError for invalid options or when the reference id is not seen,
/// NotFoundError when no image sees two markers, NotConvergedError when the adjustment fails.
MapBuildResult buildMarkerMap(const std::vector<MapBuildView>& views, const CameraModel& camera,
                              const std::string& dictionary_name, const std::string& name,
                              const MapBuildOptions& options = {});

/// The JSON report of a build (docs/formats/map_build.md), without the document header.
nlohmann::json mapBuildReportJson(const MapBuildResult& result);

}  // namespace armcal
