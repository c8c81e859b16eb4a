// Shared by `armcal estimate` and `armcal track`: the camera-on-arm setup options and the detector
// / estimator tuning flags.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "armcal/calibration/camera_on_arm.hpp"
#include "armcal/core/error.hpp"
#include "armcal/estimation/arm_tracker.hpp"
#include "option_checks.hpp"
#include "robot_args.hpp"

namespace armcal::cli {

/// The setup files and the tuning flags.
struct SetupArgs {
  std::string robot;
  std::string base, tip;  // URDF robots: the chain's links
  std::string camera;
  std::string image_size;  // --image-size WxH of a camera file without one
  std::string map;
  std::string hand_eye;
  std::string preference = "low-elbow";
  double unreachable_px = 1.0;
  std::string refinement = "edges";
};

/// Adds --robot, --camera, --image-size, --map, --hand-eye, --prefer, --unreachable-px, --refine. With
/// `required` false the setup files may come from elsewhere (a dataset).
inline void addSetupOptions(CLI::App& app, SetupArgs& a, bool required) {
  auto* r =
      app.add_option("--robot", a.robot,
                     "Robot model: the calibrated robot YAML (armcal identify), a preset (phantomx_reactor, ur5e) or "
                     "a URDF (--base, --tip)");
  addChainOptions(app, a.base, a.tip);
  auto* c = app.add_option("--camera", a.camera, "Camera file (OpenCV YAML, armcal calibrate)");
  imageSizeOption(app, a.image_size);
  auto* m = app.add_option("--map", a.map, "Marker map file or preset (paper_a, paper_b, paper_c)");
  app.add_option("--hand-eye", a.hand_eye,
                 "File with ee_T_cam and base_T_map (armcal identify's output, a simulation truth.yaml, or "
                 "armcal.hand_eye; docs/formats/estimates.md)")
      ->required();
  if (required) {
    r->required();
    c->required();
    m->required();
  }
  app.add_option("--prefer", a.preference,
                 "Solution choice without a reference configuration: low-elbow (the paper's: links closest to "
                 "the base) or first")
      ->check(CLI::IsMember({"low-elbow", "first"}));
  app.add_option("--unreachable-px", a.unreachable_px,
                 "An image is 'unreachable' when the best arm fit leaves more than this RMS [px] (and 3x the "
                 "free camera pose's RMS)")
      ->check(armcal::cli::inRange(armcal::NumberRange::positive("px").upTo(1e4)));
  app.add_option("--refine", a.refinement, "Marker corner refinement: edges (default), subpix or none")
      ->check(CLI::IsMember({"edges", "subpix", "none"}));
}

/// Tracker options from the flags.
inline TrackerOptions trackerOptions(const SetupArgs& a) {
  TrackerOptions o;
  o.detector.refinement = parseCornerRefinement(a.refinement, "--refine");
  o.estimator.preference = a.preference == "low-elbow" ? IkPreference::kLowElbow : IkPreference::kNearest;
  o.estimator.unreachable_rms_px = a.unreachable_px;
  return o;
}

}  // namespace armcal::cli
