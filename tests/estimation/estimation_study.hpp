// A simulated camera-on-arm study for the estimation tests: ident's simulator (true arm with DH
// deviations, joint readings quantised like the AX-12's 0.29° steps, camera mount, map on the
// floor) and the project's renderer, with the true joint angles as ground truth.
#pragma once

#include <vector>

#include "armcal/calibration/camera_on_arm.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal::test {

/// The paper's camera scaled by `f` (same field of view, f² of the pixels).
inline CameraModel scaledPaperCamera(double f) {
  CameraModel c = paperBaslerCamera();
  c.width = static_cast<int>(std::lround(c.width * f));
  c.height = static_cast<int>(std::lround(c.height * f));
  c.fx *= f;
  c.fy *= f;
  c.cx = (c.cx + 0.5) * f - 0.5;
  c.cy = (c.cy + 0.5) * f - 0.5;
  return c;
}

struct Study {
  SimulationOptions options;
  SimulationPlan plan;
  CameraOnArm truth_setup;  ///< The TRUE arm, mount and map placement.
};

/// `candidates` > poses: the samples are planned by O1 among that many (the simulator's default is
/// 400); 0: random configurations (the estimation tests' studies). `held_out` extra random samples.
/// `map`: the map in the world (default paper_a; a 3-D map is rendered as a scene of sheets).
inline Study makeStudy(int poses, std::uint64_t seed, const CameraModel& camera, int candidates = 0, int held_out = 0,
                       const MarkerMap& map = markerMapPreset("paper_a")) {
  Study s;
  s.options.nominal = phantomxReactor();
  s.options.camera = camera;
  s.options.map = map;
  s.options.poses = poses;
  s.options.seed = seed;
  s.options.candidates = candidates;
  s.options.held_out = held_out;
  s.plan = planSimulation(s.options);
  s.truth_setup.robot = s.plan.truth;
  s.truth_setup.camera = camera;
  s.truth_setup.map = s.options.map;
  s.truth_setup.ee_T_cam = s.options.ee_T_cam;
  s.truth_setup.base_T_map = s.options.base_T_map;
  return s;
}

/// The image the camera takes at the true joint angles q_true.
inline cv::Mat renderAt(const Study& s, const Eigen::VectorXd& q_true, std::uint64_t noise_seed) {
  const MarkerMapTexture tex(s.options.map);
  RenderOptions r = s.options.render;
  r.noise_seed = noise_seed;
  return renderPlanarTarget(s.options.camera, tex, camTMapAt(s.truth_setup, q_true), r);
}

}  // namespace armcal::test
