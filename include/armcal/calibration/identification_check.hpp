// armcal/calibration/identification_check.hpp — the plausibility gate of an identification.
//
// Levenberg–Marquardt converges on anything: a dataset in which two samples' images are swapped
// "identifies" at an RMS of hundreds of pixels, and a model written from it is garbage that looks
// like a result. The gate compares each sample's reprojection RMS under the identified model (at
// its joint readings) with two yardsticks that do not depend on the model:
//  - the corner noise: the RMS of each image's own map pose (PnP on that image alone; its median
//    over the samples), which is what the detector achieves on these images;
//  - the typical sample: the median of the per-sample model RMS (reading noise and a few pixels of
//    model error inflate every sample alike; a wrong image or reading inflates one).
// A sample far above both (8x the median and 20x the corner noise, and at least 5 px) is a suspect;
// the gate fails when there is a suspect, when the fit RMS itself is 20x the corner noise (and at
// least 3 px: with noisy readings the per-sample RMS at the readings is larger by design), or
// when most markers were down-weighted as outliers. The message names the suspects and the likely
// causes (swapped images, wrong readings, readings in the wrong unit).
//
//   const auto check = armcal::checkIdentification(problem, result);
//   if (!check.plausible) throw armcal::ImplausibleError(check.message);
#pragma once

#include <string>
#include <vector>

#include "armcal/calibration/identification.hpp"

namespace armcal {

/// One sample's fit (see the header comment).
struct SampleFit {
  std::string name;         ///< Sample name.
  double model_rms_px = 0;  ///< Corner RMS under the identified model at the readings, px.
  double free_rms_px = 0;   ///< Corner RMS of the image's own map pose (PnP), px.
};

/// Outcome of checkIdentification.
struct IdentificationCheck {
  std::vector<SampleFit> samples;     ///< Every fitted sample, in problem order.
  double corner_noise_px = 0;         ///< Median free_rms_px.
  double typical_rms_px = 0;          ///< Median model_rms_px.
  std::vector<std::string> suspects;  ///< Samples far off the others, worst first.
  bool plausible = true;              ///< False: do not use the result.
  std::string message;                ///< Why not, naming the suspects ("" when plausible).
};

/// The plausibility gate (see the header comment) of `result` solved from `problem`.
IdentificationCheck checkIdentification(const IdentificationProblem& problem, const IdentificationResult& result);

}  // namespace armcal
