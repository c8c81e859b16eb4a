// armcal/sim/sensor_response.hpp — the camera's transfer curve from irradiance to grey level.
//
// The renderer works in linear grey levels E (0–255 = what an ideal linear 8-bit sensor would
// record: black ink, white paper, background; docs/markers_detection.md). A real camera's output
// is a non-linear, offset and clipped version of it:
//
//   D = min(saturation, offset + gain · 255 · (max(E, 0) / 255)^(1/gamma))
//
// then rounded and clipped to 0–255 with the rest of the image. gamma = 1 is linear; gamma = 2.2
// is the usual display encoding (sRGB is close to it), which brightens mid-tones. `saturation`
// clips highlights below 255 (a sensor's full well, or a camera's knee). The defaults (gain 1,
// offset 0, gamma 1, saturation 255) are the identity and leave the image untouched.
//
// The curve is applied after the sensor noise (noise is formed in linear light, in the pixel) and
// before the 8-bit quantisation, the Bayer demosaic and JPEG.
//
//   armcal::SensorResponse r;
//   r.gamma = 2.2;
//   r.saturation = 240;
//   armcal::applySensorResponse(image, r);  // CV_32FC1 linear grey levels → encoded grey levels
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// Gain, offset, gamma and saturation of the sensor's transfer curve (formula above).
struct SensorResponse {
  double gain = 1;          ///< Multiplies the encoded signal (> 0, ≤ 100). Default 1.
  double offset = 0;        ///< Grey levels added after the gain (black level of the camera), −255..255. Default 0.
  double gamma = 1;         ///< Encoding exponent: D ∝ E^(1/gamma) (0.1–10). Default 1 (linear).
  double saturation = 255;  ///< Output clips here, grey levels (1–255). Default 255.

  /// False with a reason in `*error` when a value is out of its range or not finite.
  bool isValid(std::string* error) const;
  /// True for the defaults (the curve is the identity on 0–255).
  bool isIdentity() const;
  /// The curve at one linear grey level E.
  double apply(double linear_grey) const;
};

/// Applies the curve to every pixel of `image` (CV_32FC1) in place. Throws InputError when the
/// response is invalid.
void applySensorResponse(cv::Mat1f& image, const SensorResponse& response);

}  // namespace armcal
