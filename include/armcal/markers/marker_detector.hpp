// armcal/markers/marker_detector.hpp — find the markers of a map in an image, with sub-pixel corners.
//
// Detection runs in three stages:
//  1. **Candidates.** With *hints* (predicted corners, e.g. from the previous frame's map pose, see
//     `predictMarkerHints`) there is no search: each hinted marker is refined at its predicted place
//     and its id is verified by reading its bits. A hint that fails is predicted again from the
//     largest marker that succeeded (its pose re-anchors the map) and retried; one that still fails
//     near the image border (within `hint_search_px`) is taken to have left the view; any other
//     failure runs the search instead, so hints do not lose markers that are in view. Markers
//     without a hint are not searched for on this path.
//     Without hints the *fast search* runs first (edge-line refinement only): dark convex
//     quadrilaterals are found on a coarse level (the largest power-of-two downscale that keeps the
//     larger side ≥ `coarse_size`, 1/8 for a 2430×1984 frame), their bits are read from the
//     full-resolution image through each quadrilateral and their corners refined at full
//     resolution; the map's other markers are then looked for where the found ones predict them.
//     When that does not account for every map marker in view (nothing at the coarse level,
//     markers smaller than `coarse_min_marker_px` there, an occluded marker), the *thorough
//     search* runs: OpenCV's ArUco detector on the image downscaled so that its width is at most
//     `max_candidate_width` (and at full resolution when that finds nothing). Ids that are not in
//     the map are counted as `foreign_ids` (those the search that ran could see: the fast search
//     only sees markers of ≥ `coarse_min_marker_px` coarse pixels) and otherwise ignored.
//  2. **Corners at full resolution** (`CornerRefinement::kEdgeLines`, the default). Each of the four
//     outer edges of the black border is sampled at `edge_samples` points; at each point the
//     intensity profile along the edge normal is searched for the white→black step, located to
//     sub-pixel precision (first-moment "area" locator over a window around the strongest step) and
//     weighted by its contrast. The edge
//     points are undistorted with the camera model, a straight line is fitted to each edge in
//     undistorted normalised coordinates (total least squares, with one round of outlier rejection),
//     neighbouring lines are intersected and the intersections are distorted back to pixels. This
//     uses all of an edge's pixels instead of a corner's neighbourhood and it honours lens
//     distortion, so corners are far more precise than a corner-window refinement. The first pass
//     searches a band around the candidate's edges; later passes (`refine_iterations`) re-locate
//     every edge sample at the current line.
//  3. **Per-marker pose**: both IPPE candidates with their errors (armcal/markers/marker_pose.hpp).
//
// The same map id seen twice (a reprint of a marker, a reflection) is resolved by consistency with
// the other markers: the copy whose corners agree with the map pose implied by the remaining
// markers is kept, the other is reported in `rejected`; with no other marker to decide, both are
// rejected.
//
// Corner order is docs/conventions.md's (top-left, top-right, bottom-right, bottom-left of the
// upright marker; pixel centres at integer coordinates).
//
//   armcal::MarkerMap map = armcal::markerMapPreset("paper_a");
//   armcal::CameraModel cam = armcal::paperBaslerCamera();
//   cv::Mat img = cv::imread("frame.png", cv::IMREAD_GRAYSCALE);
//   armcal::MarkerDetections d = armcal::detectMapMarkers(img, map, cam);
//   for (const auto& m : d.markers) std::cout << m.id << " " << m.corners_px[0].transpose() << "\n";
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_pose.hpp"

namespace armcal {

/// How corners are refined after the candidate search.
enum class CornerRefinement {
  kNone,          ///< Corners of the candidate polygon (scaled up from the downscaled search).
  kOpenCvSubpix,  ///< cv::cornerSubPix at full resolution (OpenCV's CORNER_REFINE_SUBPIX).
  kEdgeLines,     ///< Sub-pixel edge points → undistorted straight-line fits → intersections (default).
};

/// Parses "none", "subpix" or "edges"; throws InputError naming `what` otherwise.
CornerRefinement parseCornerRefinement(const std::string& name, const std::string& what);
/// "none", "subpix" or "edges".
std::string toString(CornerRefinement refinement);

/// Parameters of detectMapMarkers. Defaults suit both 640×480 photos and 2430×1984 frames.
struct MarkerDetectorOptions {
  /// Corner refinement method. Default kEdgeLines.
  CornerRefinement refinement = CornerRefinement::kEdgeLines;
  /// Fast search without hints (kEdgeLines only): quadrilaterals are found on the image downscaled
  /// by the largest power of two that keeps its larger side ≥ this (pixels), their bits are read
  /// and their corners refined at full resolution. 0 disables it. Default 256 (a 2430×1984 frame is
  /// searched at 1/8: 303×248 px; a 640×480 photo at 1/2).
  int coarse_size = 256;
  /// Smallest marker side (pixels of the coarse image) the fast search accepts. Smaller markers are
  /// found by the map prediction or the thorough search. Default 20.
  double coarse_min_marker_px = 20;
  /// The thorough search (OpenCV's detector; used when the fast search does not account for every map
  /// marker in view) runs on the image downscaled by the smallest integer factor that makes its width
  /// ≤ this (pixels); 0 searches at full resolution. Default 640.
  int max_candidate_width = 640;
  /// When the thorough search finds no map marker on the downscaled image, search again at full
  /// resolution (markers may be too small for the downscaled image). Default true.
  bool full_resolution_fallback = true;
  /// Use OpenCV's ArUco3 candidate search (faster thresholding) on the downscaled image. Default false.
  bool aruco3_candidates = false;
  /// Smallest marker side to find, as a fraction of the downscaled image's larger side (OpenCV's
  /// minMarkerLengthRatioOriginalImg when aruco3_candidates; otherwise minMarkerPerimeterRate/4).
  /// Default 0.03 (≈ 20 px in a 640-px image).
  double min_marker_ratio = 0.03;
  /// Edge samples per marker edge for kEdgeLines (the first pass uses a third). Default 32.
  int edge_samples = 32;
  /// Fraction of each edge skipped at both ends (near corners the neighbouring edge blurs in). Default 0.12.
  double edge_margin = 0.12;
  /// Refinement passes for kEdgeLines: the first searches each edge's step in a ±first_search_px
  /// band (a third of the samples), the others re-locate every sample at the current line. Default 2.
  int refine_iterations = 2;
  /// Half-width (px) of the window over which an edge point is located (first-moment / area
  /// locator, exact for symmetric blur). Must exceed the blur's ~2σ and stay below a bit cell.
  /// Default 2.5 px.
  double edge_window_px = 2.5;
  /// Half-width (px) of the first pass's normal search; 0 picks 1.5 × the downscale factor + 1.5 px.
  double first_search_px = 0;
  /// A marker whose refined edges fit their lines worse than this RMS (px) keeps its unrefined
  /// corners (and is reported with edge_rms_px < 0). Default 1.0 px.
  double max_edge_rms_px = 1.0;
  /// Half-width (px) of the first-pass normal search around hinted corners (how far the marker may
  /// have moved since the hint was predicted). Default 20 px.
  double hint_search_px = 20;
  /// Duplicate resolution: a copy is consistent when its corners are within this many pixels
  /// (RMS) of where the other markers' poses put them. Default 3 px.
  double duplicate_tolerance_px = 3;
  /// Ambiguity thresholds of the per-marker poses.
  MarkerPoseOptions pose;
  /// True when the options make sense; otherwise false with the reason in *error.
  bool IsValid(std::string* error) const;
};

/// Predicted corners of one map marker (e.g. from the previous frame), used to skip the search.
struct MarkerHint {
  int id = 0;                ///< Map marker id.
  MarkerCorners corners_px;  ///< Predicted corners, px (conventions' order).
};

/// One detected map marker.
struct MarkerDetection {
  int id = 0;                ///< Marker id (in the map's dictionary).
  int map_index = -1;        ///< Index into MarkerMap::markers.
  MarkerCorners corners_px;  ///< Corners, px (conventions' order).
  /// RMS distance (px) of the edge samples from their fitted lines (kEdgeLines); −1 when the
  /// corners were not refined by edge fitting.
  double edge_rms_px = -1;
  SingleMarkerPose pose;  ///< Both IPPE candidates of cam_T_marker.
};

/// A detection that was dropped, with the reason.
struct RejectedDetection {
  int id = 0;                ///< Marker id.
  MarkerCorners corners_px;  ///< Its corners, px.
  std::string reason;        ///< Why it was dropped (e.g. duplicated id inconsistent with the map).
};

/// The markers of one map found in one image.
struct MarkerDetections {
  std::vector<MarkerDetection> markers;     ///< Found map markers, sorted by id.
  std::vector<RejectedDetection> rejected;  ///< Dropped detections (duplicated ids).
  std::vector<int> foreign_ids;             ///< Decoded ids of the dictionary that are not in the map.
  int downscale = 1;                        ///< Downscale factor of the candidate search (1 = none).
  bool used_hints = false;                  ///< True when the hints were verified and the search skipped.
  /// True when the fast coarse-level search accounted for every map marker in view (then
  /// `downscale` is the coarse factor).
  bool used_coarse_search = false;
};

/// Finds the markers of `map` in `image` (8-bit grey or BGR, the camera's size). Throws InputError
/// when the image is empty, not 8-bit, or its size differs from camera.width × camera.height
/// (naming both), or when the options are invalid. Finding nothing is not an error here (the
/// result is empty; callers decide, e.g. the CLI throws NotFoundError).
MarkerDetections detectMapMarkers(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera,
                                  const MarkerDetectorOptions& options = {}, const std::vector<MarkerHint>& hints = {});

/// Predicted corners of every map marker that projects inside the image at `cam_T_map` (the
/// previous frame's pose, or a pose predicted from the arm's kinematics) with its printed face
/// toward the camera (markers of a 3-D map facing away are left out; occlusion is not modelled).
std::vector<MarkerHint> predictMarkerHints(const MarkerMap& map, const CameraModel& camera, const Pose& cam_T_map);

/// Refines the corners of one marker by edge fitting (stage 2 above) in an 8-bit grey image;
/// `search_px` is the first pass's half-width, `cells_per_side` the marker's bit cells across
/// (markerSize + 2; it bounds the locator window to 0.4 cell). Returns false (corners untouched)
/// when an edge cannot be found; on success writes the RMS line-fit residual (px) to *edge_rms_px.
bool refineCornersByEdges(const cv::Mat& gray, const CameraModel& camera, MarkerCorners& corners_px, double search_px,
                          const MarkerDetectorOptions& options, double* edge_rms_px, int cells_per_side = 8);

}  // namespace armcal
