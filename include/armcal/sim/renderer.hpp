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
//   3. photometry: linear grey = black_level + (white_level − black_level)·reflectance;
//      `background` grey outside the sheet and where rays miss the plane.
//   4. image formation (each model in its own header, all off by default; in this order):
//      Gaussian blur of σ = blur_sigma_px, then a further PSF `psf` (defocus disk, linear motion;
//      psf.hpp); vignetting (vignetting.hpp); the Bayer mosaic's channel gains (color_filter.hpp);
//      Poisson shot + read noise in electrons (shot_noise.hpp); additive Gaussian noise of
//      σ = noise_sigma grey levels from a seeded generator (same seed → same image); the sensor's
//      transfer curve (gain, offset, gamma, saturation; sensor_response.hpp); rounding and clipping
//      to 8 bits; demosaicing to grey (color_filter.hpp); JPEG at a quality (jpeg_compression.hpp).
//      `sampling` and `raster_texel_m` choose how step 2 reads the texture (texture_sampling.hpp);
//      `shift_u_px`, `shift_v_px` move the whole image (renderedCamera()).
//   With the defaults the output is bit-identical to the renderer before these models existed.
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
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/sim/color_filter.hpp"
#include "armcal/sim/jpeg_compression.hpp"
#include "armcal/sim/planar_texture.hpp"
#include "armcal/sim/psf.hpp"
#include "armcal/sim/sensor_response.hpp"
#include "armcal/sim/shot_noise.hpp"
#include "armcal/sim/texture_sampling.hpp"
#include "armcal/sim/vignetting.hpp"

namespace armcal {

/// How to render: photometry, optics, sensor noise, anti-aliasing, threads.
struct RenderOptions {
  double black_level = 25;       ///< Grey level of reflectance 0 (black ink), 0–255. Default 25.
  double white_level = 225;      ///< Grey level of reflectance 1 (white paper), 0–255. Default 225.
  double background = 70;        ///< Grey level outside the sheet, 0–255. Default 70.
  double blur_sigma_px = 0;      ///< Optical blur: Gaussian σ in pixels; 0 = none. Default 0.
  double noise_sigma = 0;        ///< Sensor noise: Gaussian σ in grey levels; 0 = none. Default 0.
  std::uint64_t noise_seed = 1;  ///< Seed of the noise generator. Default 1.
  int edge_samples = 16;         ///< N of the N×N (sheared) supersampling grid in edge pixels (1–64). Default 16.
  int threads = 0;               ///< Worker threads; 0 = armcal::defaultThreadCount(). Default 0.
  TextureSampling sampling = TextureSampling::kAdaptiveArea;  ///< Rays per pixel (texture_sampling.hpp). Default area.
  double raster_texel_m =
      0;  ///< > 0: read the texture from a raster of this texel size, metres (bilinear); 0 = exact. Default 0.
  PointSpreadFunction psf;  ///< A PSF applied after the Gaussian blur (disk, motion, another Gaussian). Default none.
  Vignetting vignetting;    ///< Radial fall-off of the irradiance. Default none.
  ColorFilter bayer;        ///< Bayer mosaic + demosaic to grey. Default none (monochrome).
  ShotNoise shot_noise;     ///< Poisson shot noise + read noise, electrons. Default none.
  SensorResponse response;  ///< Gain, offset, gamma, saturation. Default identity.
  JpegCompression jpeg;     ///< JPEG round trip at a quality. Default none.
  double shift_u_px =
      0;  ///< Whole-image shift along +u, px (|shift| ≤ 10): content at q appears at q + shift. Default 0.
  double shift_v_px = 0;  ///< Whole-image shift along +v, px. Default 0.

  /// False with a reason in `*error` when a value is out of range (levels outside 0–255, negative
  /// σ, edge_samples outside 1–64, a model's own range).
  bool isValid(std::string* error) const;
  /// True when every image-formation model beyond blur and noise is at its default (the render is
  /// the renderer's original one).
  bool isPlain() const;
};

/// The camera whose projection a render with `options` follows: `camera` with its principal point
/// moved by the whole-image shift (cx + shift_u_px, cy + shift_v_px). Use it for the render's ground
/// truth (computeRenderTruth); without a shift it is `camera`.
CameraModel renderedCamera(const CameraModel& camera, const RenderOptions& options);

/// Renders `texture` seen by `camera` at `cam_T_target` (maps target-frame points to the camera
/// frame, metres). Returns a camera.height × camera.width CV_8UC1 image (a Bayer render is
/// demosaiced and converted to grey). Throws InputError when the options or the camera are invalid.
cv::Mat renderPlanarTarget(const CameraModel& camera, const PlanarTexture& texture, const Pose& cam_T_target,
                           const RenderOptions& options = {});

/// One flat textured sheet of a scene and its pose.
struct ScenePlane {
  const PlanarTexture* texture = nullptr;  ///< The sheet's texture (not owned; must outlive the call).
  Pose cam_T_plane = Pose::Identity();     ///< Maps the texture's frame (its z = 0 plane) to the camera frame.
  /// True: the texture shows from both sides (a sheet hanging free). False: it is printed on the
  /// +z face of an opaque body; seen from −z it is a blank sheet of `background` grey that still
  /// hides what lies behind it.
  bool double_sided = true;
};

/// Renders several flat sheets at once (a box's faces, sheets on a wall): as renderPlanarTarget,
/// but each sample of a pixel shows the nearest sheet whose rectangle its ray meets, so sheets
/// occlude each other correctly (depth carried across a pixel to first order); the optics and sensor
/// models of `options` apply as for one sheet, texture sampling must be the default. A double-sided sheet
/// is drawn from both sides. With one sheet the image equals renderPlanarTarget's bit for bit. Throws
/// InputError for invalid options or camera, or a plane without a texture.
cv::Mat renderPlanarScene(const CameraModel& camera, const std::vector<ScenePlane>& planes,
                          const RenderOptions& options = {});

/// Pixel rectangle [x0, x1) × [y0, y1) the renderer traces for this view (the sheet's projected
/// bounding box plus a margin, clipped to the image; the whole image when the sheet crosses the
/// plane z = 0 of the camera or reaches where the distortion model folds over). Empty when the
/// sheet is out of view.
cv::Rect renderRegion(const CameraModel& camera, const PlanarTexture& texture, const Pose& cam_T_target);

}  // namespace armcal
