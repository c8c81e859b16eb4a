// armcal/sim/psf.hpp — point-spread functions of the lens and the exposure, as pixel kernels.
//
// A PSF spreads the light of one scene point over neighbouring pixels. The renderer applies it to
// the area-sampled irradiance image (after texture sampling, before vignetting and the sensor):
//
//   • Gaussian of σ px — the soft lens of RenderOptions::blur_sigma_px (cv::GaussianBlur; kept
//     there so that today's renders stay bit-identical). Second moment σ² per axis.
//   • defocus disk of radius r px — a uniform disc (the geometric-optics image of an out-of-focus
//     point through a round aperture). Second moment r²/4 per axis.
//   • linear motion of length L px along the direction angle θ (radians from the +u axis toward
//     +v) — the camera or target moving uniformly during the exposure; the segment is centred on
//     the point, so the blur displaces nothing (the image is the mid-exposure one). Second moment
//     L²/12 along the motion, 0 across it.
//
// Disk and motion kernels are the continuous PSF integrated over each kernel pixel (k_ij = mass of
// the PSF inside pixel (i, j), supersampled 32×32 per pixel for the disk and 4096 points along the
// segment for the motion), so they sum to 1; their discrete second moment is the continuous one
// plus the binning's share (about 1/12 px² per axis for a PSF wider than a pixel: Sheppard's
// correction). A Gaussian or disk PSF is symmetric about
// every line through its centre; a motion PSF about its centre — none of them moves an edge.
//
//   armcal::PointSpreadFunction psf;
//   psf.kind = armcal::PsfKind::kDisk;
//   psf.radius_px = 1.5;
//   cv::Mat1d k = armcal::psfKernel(psf);          // 5×5, sums to 1
//   armcal::applyPsf(image, psf);                  // CV_32FC1, in place, border replicated
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// Which point-spread function (see the header's comment for the definitions).
enum class PsfKind {
  kNone,      ///< No blur.
  kGaussian,  ///< Isotropic Gaussian of `sigma_px`.
  kDisk,      ///< Uniform disc of `radius_px` (defocus).
  kMotion,    ///< Centred segment of `length_px` along `angle_rad` (linear motion).
};

/// A point-spread function in pixels.
struct PointSpreadFunction {
  PsfKind kind = PsfKind::kNone;  ///< Default none.
  double sigma_px = 0;            ///< kGaussian: σ, px (> 0, ≤ 50).
  double radius_px = 0;           ///< kDisk: radius, px (> 0, ≤ 50).
  double length_px = 0;           ///< kMotion: full length of the segment, px (> 0, ≤ 100).
  double angle_rad = 0;           ///< kMotion: direction, radians from +u toward +v (image y down).

  /// False with a reason in `*error` when the parameter of `kind` is out of range or not finite.
  bool isValid(std::string* error) const;
  /// Half-size of the kernel, px: the kernel is (2·radius()+1)², 0 for kNone.
  int radius() const;
};

/// The PSF as an odd square CV_64FC1 kernel centred on its middle element, summing to 1 (1×1
/// holding 1 for kNone). Throws InputError when the PSF is invalid.
cv::Mat1d psfKernel(const PointSpreadFunction& psf);

/// Convolves `image` (CV_32FC1) with the PSF in place; pixels outside the image repeat the border
/// pixel (a sensor continuing past its edge). Only `region` (plus the kernel's radius around it,
/// clipped to the image) is processed: the caller guarantees the image is uniform outside it.
/// Throws InputError when the PSF is invalid.
void applyPsf(cv::Mat1f& image, const PointSpreadFunction& psf, const cv::Rect& region);

/// "none", "gaussian", "disk" or "motion".
std::string toString(PsfKind kind);
/// Parses the names toString gives; InputError naming `what` otherwise.
PsfKind parsePsfKind(const std::string& name, const std::string& what);

}  // namespace armcal
