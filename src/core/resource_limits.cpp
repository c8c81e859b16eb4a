#include "armcal/core/resource_limits.hpp"

#include <atomic>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/number_check.hpp"

namespace armcal {

namespace {
std::atomic<double> g_max_megapixels{kDefaultMaxImageMegapixels};
}

double maxImageMegapixels() { return g_max_megapixels.load(); }

void setMaxImageMegapixels(double megapixels) {
  requireNumber("--max-megapixels", megapixels, NumberRange::positive("MP").upTo(1e5));
  g_max_megapixels = megapixels;
}

void checkImagePixels(const std::string& where, long long width, long long height) {
  const double mp = static_cast<double>(width) * static_cast<double>(height) / 1e6;
  const double limit = maxImageMegapixels();
  if (width <= 0 || height <= 0 || mp > limit) {
    throw InputError(where + ": " + std::to_string(width) + "x" + std::to_string(height) + " = " +
                     numberText(std::round(mp * 10) / 10) + " megapixels is beyond the limit of " + numberText(limit) +
                     " megapixels (raise it with --max-megapixels " + numberText(std::ceil(mp)) +
                     " if the image is really meant)");
  }
}

}  // namespace armcal
