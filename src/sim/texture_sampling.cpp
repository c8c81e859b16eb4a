#include "armcal/sim/texture_sampling.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/parallel.hpp"

namespace armcal {

std::string toString(TextureSampling s) {
  switch (s) {
    case TextureSampling::kAdaptiveArea:
      return "area";
    case TextureSampling::kGridArea:
      return "grid";
    case TextureSampling::kPoint:
      return "point";
  }
  return "area";
}

TextureSampling parseTextureSampling(const std::string& name, const std::string& what) {
  for (TextureSampling s : {TextureSampling::kAdaptiveArea, TextureSampling::kGridArea, TextureSampling::kPoint})
    if (name == toString(s)) return s;
  throw InputError(what + ": unknown texture sampling '" + name + "' (expected area, grid or point)");
}

RasterTexture::RasterTexture(const PlanarTexture& source, double texel_m, int threads)
    : bounds_(source.bounds()), texel_(texel_m) {
  if (!(texel_m > 0) || !std::isfinite(texel_m)) throw InputError("raster texture: the texel size must be > 0 m");
  const double w = bounds_.max_x - bounds_.min_x, h = bounds_.max_y - bounds_.min_y;
  const double n = std::ceil(w / texel_m) * std::ceil(h / texel_m);
  if (!(n <= 1e8))
    throw InputError("raster texture: " + std::to_string(texel_m) +
                     " m texels on this sheet would exceed 100 million texels");
  cols_ = std::max(1, static_cast<int>(std::ceil(w / texel_m)));
  rows_ = std::max(1, static_cast<int>(std::ceil(h / texel_m)));
  texels_.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0.f);
  constexpr int kSub = 16;
  auto at = [&](double x, double y) {
    return source.reflectance(std::min(bounds_.max_x, x), std::min(bounds_.max_y, y));
  };
  parallelFor(
      static_cast<std::size_t>(rows_),
      [&](std::size_t r) {
        const double y0 = bounds_.min_y + static_cast<double>(r) * texel_;
        for (int c = 0; c < cols_; ++c) {
          const double x0 = bounds_.min_x + c * texel_;
          // Uniform texels (corners and centre agree) take that value; the others are the mean of
          // 16×16 samples, so an edge inside a texel is placed to 1/16 texel.
          const double centre = at(x0 + 0.5 * texel_, y0 + 0.5 * texel_);
          const bool uniform = at(x0, y0) == centre && at(x0 + texel_, y0) == centre && at(x0, y0 + texel_) == centre &&
                               at(x0 + texel_, y0 + texel_) == centre;
          double value = centre;
          if (!uniform) {
            double sum = 0;
            for (int a = 0; a < kSub; ++a)
              for (int b = 0; b < kSub; ++b) sum += at(x0 + (b + 0.5) / kSub * texel_, y0 + (a + 0.5) / kSub * texel_);
            value = sum / (kSub * kSub);
          }
          texels_[r * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)] = static_cast<float>(value);
        }
      },
      threads);
}

double RasterTexture::reflectance(double x, double y) const {
  // Texel (c, r) has its centre at min + (c + 0.5)·texel.
  const double fx = std::clamp((x - bounds_.min_x) / texel_ - 0.5, 0.0, cols_ - 1.0);
  const double fy = std::clamp((y - bounds_.min_y) / texel_ - 0.5, 0.0, rows_ - 1.0);
  const int c0 = std::min(static_cast<int>(fx), cols_ - 1), r0 = std::min(static_cast<int>(fy), rows_ - 1);
  const int c1 = std::min(c0 + 1, cols_ - 1), r1 = std::min(r0 + 1, rows_ - 1);
  const double ax = fx - c0, ay = fy - r0;
  auto at = [&](int r, int c) {
    return static_cast<double>(
        texels_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)]);
  };
  return (1 - ay) * ((1 - ax) * at(r0, c0) + ax * at(r0, c1)) + ay * ((1 - ax) * at(r1, c0) + ax * at(r1, c1));
}

}  // namespace armcal
