// armcal/sim/vignetting.hpp — the lens's fall-off of brightness toward the image corners.
//
// Irradiance is multiplied by
//
//   V(u, v) = 1 − strength · (ρ / ρ_max)²,   ρ = |(u, v) − (cx, cy)| px,
//
// with ρ_max the distance from the principal point to the farthest image corner, so the corners
// receive (1 − strength) of the centre's light (strength 0.3 ≈ a fast lens wide open). It is a
// smooth gain: it changes the contrast of an edge and tilts the grey levels across it by a few
// hundredths of a grey level per pixel, which is what a real lens does to a corner locator. The
// renderer applies it after the PSF and before the sensor noise.
//
//   armcal::Vignetting vig;
//   vig.strength = 0.3;
//   armcal::applyVignetting(image, vig, cam.cx, cam.cy);
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// Radial brightness fall-off (formula above).
struct Vignetting {
  double strength = 0;  ///< Fraction of light lost at the farthest corner, 0–0.95; 0 = none. Default 0.

  /// False with a reason in `*error` when strength is outside 0..0.95 or not finite.
  bool isValid(std::string* error) const;
  /// The gain V at pixel (u, v) of an image of `size` with principal point (cx, cy), px.
  double gain(double u, double v, cv::Size size, double cx, double cy) const;
};

/// Multiplies every pixel of `image` (CV_32FC1) by V in place; (cx, cy) is the principal point, px.
/// Throws InputError when the vignetting is invalid.
void applyVignetting(cv::Mat1f& image, const Vignetting& vignetting, double cx, double cy);

}  // namespace armcal
