#include "armcal/calibration/identification_check.hpp"

#include <algorithm>
#include <cstdio>

#include "armcal/calibration/map_observation.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string px(double v) {
  char b[32];
  std::snprintf(b, sizeof b, v < 10 ? "%.2f px" : "%.0f px", v);
  return b;
}
}  // namespace

IdentificationCheck checkIdentification(const IdentificationProblem& problem, const IdentificationResult& result) {
  IdentificationCheck c;
  std::vector<double> model, free;
  std::size_t markers = 0;
  for (const auto& s : problem.samples) {
    SampleFit f;
    f.name = s.name;
    const Pose cam_T_map = (forwardKinematics(result.model, s.q) * result.ee_T_cam).inverse() * result.base_T_map;
    f.model_rms_px = observationRms(s.observation, result.camera, cam_T_map);
    f.free_rms_px = observationRms(s.observation, result.camera, estimateCamTMap(s.observation, result.camera));
    model.push_back(f.model_rms_px);
    free.push_back(f.free_rms_px);
    markers += s.observation.markers();
    c.samples.push_back(f);
  }
  c.corner_noise_px = median(free);
  c.typical_rms_px = median(model);
  const double noise = std::max(c.corner_noise_px, 0.05);  // a perfect render must not make every pixel suspect

  std::vector<const SampleFit*> bad;
  for (const auto& f : c.samples) {
    if (f.model_rms_px > std::max({8 * c.typical_rms_px, 20 * noise, 5.0})) bad.push_back(&f);
  }
  std::sort(bad.begin(), bad.end(),
            [](const SampleFit* a, const SampleFit* b) { return a->model_rms_px > b->model_rms_px; });
  for (const SampleFit* f : bad) c.suspects.push_back(f->name);

  const std::string head = "the identified model does not explain the images: fit RMS " + px(result.rms_px) +
                           " against a corner noise of " + px(c.corner_noise_px) + " (each image's own map pose); ";
  if (!bad.empty()) {
    std::string list;
    for (std::size_t k = 0; k < bad.size() && k < 8; ++k)
      list += (k ? ", " : "") + bad[k]->name + " (" + px(bad[k]->model_rms_px) + ")";
    if (bad.size() > 8) list += " and " + std::to_string(bad.size() - 8) + " more";
    c.plausible = false;
    c.message = head + "sample" + (bad.size() > 1 ? "s " : " ") + list + " are far off the others (median " +
                px(c.typical_rms_px) +
                "). Likely swapped images or wrong joint readings for them: check those samples in the dataset "
                "(image file and q), or remove them; nothing was written";
  } else if (result.rms_px > std::max(20 * noise, 3.0)) {
    c.plausible = false;
    c.message = head + "no sample stands out (median at the readings " + px(c.typical_rms_px) +
                "). Likely the joint readings are in another unit or order than the dataset says (joint_units), "
                "the robot model or camera file is not the one of these images, or the map file does not match "
                "the print; nothing was written";
  } else if (markers > 0 && 2 * result.outlier_markers > markers) {
    c.plausible = false;
    c.message = head + std::to_string(result.outlier_markers) + " of " + std::to_string(markers) +
                " markers were treated as outliers: the robust loss carried the fit, not the data. Check the "
                "dataset (readings, images) and --loss-scale; nothing was written";
  }
  return c;
}

}  // namespace armcal
