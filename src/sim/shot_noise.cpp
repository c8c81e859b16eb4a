#include "armcal/sim/shot_noise.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/core/parallel.hpp"

namespace armcal {

bool ShotNoise::isValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!std::isfinite(gain) || gain < 0 || gain > 10)
    return fail("shot noise gain must be in 0..10 grey levels per electron");
  if (!std::isfinite(read_noise_e) || read_noise_e < 0 || read_noise_e > 1e6)
    return fail("read noise must be in 0..1e6 electrons");
  return true;
}

void addShotNoise(cv::Mat1f& image, const ShotNoise& n, std::uint64_t seed, int threads) {
  std::string why;
  if (!n.isValid(&why)) throw InputError("shot noise: " + why);
  if (!n.enabled()) return;
  parallelFor(
      static_cast<std::size_t>(image.rows),
      [&](std::size_t row) {
        // splitmix-style decorrelation of the row streams
        std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + row * 0xBF58476D1CE4E5B9ULL + 1);
        std::normal_distribution<double> read(0.0, 1.0);
        float* p = image.ptr<float>(static_cast<int>(row));
        for (int u = 0; u < image.cols; ++u) {
          const double electrons = std::max(0.0, static_cast<double>(p[u])) / n.gain;
          std::poisson_distribution<long long> shot(electrons > 0 ? electrons : 1e-300);
          double count = electrons > 0 ? static_cast<double>(shot(rng)) : 0.0;
          if (n.read_noise_e > 0) count += n.read_noise_e * read(rng);
          p[u] = static_cast<float>(n.gain * count);
        }
      },
      threads);
}

}  // namespace armcal
