#include "armcal/sim/sensor_response.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"

namespace armcal {

bool SensorResponse::isValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(gain) || gain <= 0 || gain > 100) return fail("response gain must be in (0, 100]");
  if (!finite(offset) || offset < -255 || offset > 255) return fail("response offset must be in -255..255 grey levels");
  if (!finite(gamma) || gamma < 0.1 || gamma > 10) return fail("response gamma must be in 0.1..10");
  if (!finite(saturation) || saturation < 1 || saturation > 255)
    return fail("response saturation must be in 1..255 grey levels");
  return true;
}

bool SensorResponse::isIdentity() const { return gain == 1 && offset == 0 && gamma == 1 && saturation == 255; }

double SensorResponse::apply(double e) const {
  const double x = std::max(e, 0.0) / 255.0;
  const double encoded = gamma == 1 ? x : std::pow(x, 1.0 / gamma);
  return std::min(saturation, offset + gain * 255.0 * encoded);
}

void applySensorResponse(cv::Mat1f& image, const SensorResponse& r) {
  std::string why;
  if (!r.isValid(&why)) throw InputError("sensor response: " + why);
  if (r.isIdentity()) return;
  for (int v = 0; v < image.rows; ++v) {
    float* p = image.ptr<float>(v);
    for (int u = 0; u < image.cols; ++u) p[u] = static_cast<float>(r.apply(p[u]));
  }
}

}  // namespace armcal
