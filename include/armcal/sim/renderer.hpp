// armcal/sim/renderer.hpp — photorealistic-enough images of a planar target, with exact truth.
//
// renderPlanarTarget() draws a PlanarTexture (a chessboard, a ChArUco board, a marker map) seen by
// a CameraModel at a pose cam_T_target, the way the real camera would record it:
//
//   1. geometry: for every pixel centre (u, v) (integer coordinates are pixel centres,
//      docs/conventions.md) the camera's own distortion is inverted (CameraModel::unproject) and the
//      ray is intersected with the target's z = 0 plane. Only pixels inside the projected bounding
//      box of the sheet are traced; the rest is background.
//   2. anti-aliasing (area sampling): the pixel's square footprint is mapped into the plane through
//      the local Jacobian of pixel → plane (distortion + perspective, exact at the centre). If the
//      texture differs between the footprint's 4 corners and its centre the pixel is supersampled
//      on a sheared N×N grid (`edge_samples`; N² distinct offsets along each pixel axis, so an
//      axis-aligned edge is placed to 1/N² px) and averaged; uniform pixels take the centre value. A straight
//      edge that crosses a pixel always separates its corners, so no edge is missed; features much
//      smaller than a pixel may be.
//   3. photometry: grey = black_level + (white_level − black_level)·reflectance; `background` grey
//      outside the sheet and where rays miss the plane.
//   4. optics and sensor: Gaussian blur of σ = blur_sigma_px, then additive Gaussian noise of
//      σ = noise_sigma grey levels from a seeded generator (same seed → same image), rounded and
//      clipped to 8 bits.
//
// Rows are traced on all cores (armcal::parallelFor). A 2430×1984 frame of the paper's camera
// renders in well under a second on one core. The ground truth for a render (every requested 3-D
// point's exact pixel and visibility) comes from render_truth.hpp.
//
//   armcal::CameraModel cam = armcal::paperBaslerCamera();
//   armcal::ChessboardTexture board(6, 8, 0.020, 0.010);
//   armcal::Pose cam_T_target = armcal::Pose::Identity();
//   cam_T_target.translation() = Eigen::Vector3d(-0.05, -0.07, 1.2);
//   armcal::RenderOptions opt;
//   opt.blur_sigma_px = 1.0;
//   opt.noise_sigma = 2.0;
//   cv::Mat img = armcal::renderPlanarTarget(cam, board, cam_T_target, opt);  // CV_8UC1
//
// API stability: other modules render through this header; fields may be added to RenderOptions
// but existing fields and their defaults keep their meaning.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/sim/planar_texture.hpp"

namespace armcal {

/// How to render: photometry, optics, sensor noise, anti-aliasing, threads.
struct RenderOptions {
  double black_level = 25;     ///< Grey level of reflectance 0 (black ink), 0–255. Default 25.
  double white_level = 225;    ///< Grey level of reflectance 1 (white paper), 0–255. Default 225.
  double background = 70;      ///< Grey level outside the sheet, 0–255. Default 70.
  double blur_sigma_px = 0;    ///< Optical blur: Gaussian σ in pixels; 0 = none. Default 0.
  double noise_sigma = 0;      ///< Sensor noise: Gaussian σ in grey levels; 0 = none. Default 0.
  std::uint64_t noise_seed = 1;  ///< Seed of the noise generator. Default 1.
  int edge_samples = 16;       ///< N of the N×N (sheared) supersampling grid in edge pixels (1–64). Default 16.
  int threads = 0;             ///< Worker threads; 0 = armcal::defaultThreadCount(). Default 0.

  /// False with a reason in `*error` when a value is out of range (levels outside 0–255, negative
  /// σ, edge_samples outside 1–64).
  bool isValid(std::string* error) const;
};

/// Renders `texture` seen by `camera` at `cam_T_target` (maps target-frame points to the camera
/// frame, metres). Returns a camera.height × camera.width CV_8UC1 image. Throws InputError when
/// the options or the camera are invalid.
cv::Mat renderPlanarTarget(const CameraModel& camera, const PlanarTexture& texture,
                           const Pose& cam_T_target, const RenderOptions& options = {});

/// Pixel rectangle [x0, x1) × [y0, y1) the renderer traces for this view (the sheet's projected
/// bounding box plus a margin, clipped to the image; the whole image when the sheet crosses the
/// plane z = 0 of the camera or reaches where the distortion model folds over). Empty when the
/// sheet is out of view.
cv::Rect renderRegion(const CameraModel& camera, const PlanarTexture& texture, const Pose& cam_T_target);

}  // namespace armcal
