// armcal/sim/shot_noise.hpp — photon shot noise and read noise, counted in electrons.
//
// A pixel that records a mean of E linear grey levels collected E / gain electrons on average,
// where gain is the camera's conversion gain in grey levels per electron. The count is Poisson
// distributed (shot noise), the readout adds Gaussian read noise of σ_read electrons, and the
// result is converted back:
//
//   D = gain · (Poisson(E / gain) + N(0, σ_read²))
//
// so that in grey levels   mean D = E   and   var D = gain · E + (gain · σ_read)².
// Bright pixels are noisier than dark ones, unlike RenderOptions::noise_sigma's constant Gaussian
// (the two can be combined; noise_sigma is added after this). A machine-vision sensor at 8 bits
// has gain ≈ 0.02–0.1 grey levels/e⁻ (a full well of 2 500–12 000 e⁻ over 255 levels) and read
// noise 2–10 e⁻.
//
// Each image row draws from its own generator (std::mt19937_64 seeded from `seed` and the row), so
// the same seed gives the same image whatever the number of threads.
//
//   armcal::ShotNoise n;
//   n.gain = 0.05;           // grey levels per electron
//   n.read_noise_e = 5;
//   armcal::addShotNoise(image, n, 7);
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// Poisson shot noise plus Gaussian read noise (formula above).
struct ShotNoise {
  double gain = 0;          ///< Conversion gain, grey levels per electron; 0 = no shot/read noise. Default 0.
  double read_noise_e = 0;  ///< Read noise σ, electrons (≥ 0). Default 0.

  /// False with a reason in `*error` when a value is negative, not finite or gain > 10.
  bool isValid(std::string* error) const;
  /// True when it adds noise (gain > 0).
  bool enabled() const { return gain > 0; }
};

/// Replaces every pixel of `image` (CV_32FC1, linear grey levels, negative values taken as 0) by a
/// noisy reading as above, from generators seeded by `seed`; rows run on `threads` workers
/// (0 = armcal::defaultThreadCount()). Throws InputError when the noise model is invalid.
void addShotNoise(cv::Mat1f& image, const ShotNoise& noise, std::uint64_t seed, int threads = 0);

}  // namespace armcal
