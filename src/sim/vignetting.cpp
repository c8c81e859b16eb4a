#include "armcal/sim/vignetting.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"

namespace armcal {

bool Vignetting::isValid(std::string* error) const {
  if (std::isfinite(strength) && strength >= 0 && strength <= 0.95) return true;
  if (error) *error = "vignetting strength must be in 0..0.95";
  return false;
}

namespace {

// Squared distance from (cx, cy) to the farthest image corner (the corners of the outer pixels).
double cornerRadius2(cv::Size size, double cx, double cy) {
  double r2_max = 0;
  for (double x : {-0.5, size.width - 0.5})
    for (double y : {-0.5, size.height - 0.5}) r2_max = std::max(r2_max, (x - cx) * (x - cx) + (y - cy) * (y - cy));
  return std::max(r2_max, 1e-12);
}

}  // namespace

double Vignetting::gain(double u, double v, cv::Size size, double cx, double cy) const {
  const double r2 = (u - cx) * (u - cx) + (v - cy) * (v - cy);
  return 1 - strength * r2 / cornerRadius2(size, cx, cy);
}

void applyVignetting(cv::Mat1f& image, const Vignetting& vig, double cx, double cy) {
  std::string why;
  if (!vig.isValid(&why)) throw InputError("vignetting: " + why);
  if (vig.strength == 0) return;
  const double k = vig.strength / cornerRadius2(image.size(), cx, cy);
  for (int v = 0; v < image.rows; ++v) {
    float* p = image.ptr<float>(v);
    const double dv2 = (v - cy) * (v - cy);
    for (int u = 0; u < image.cols; ++u) p[u] = static_cast<float>(p[u] * (1 - k * ((u - cx) * (u - cx) + dv2)));
  }
}

}  // namespace armcal
