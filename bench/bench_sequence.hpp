// The moving-arm sequence bench_track and bench_live_track share: the simulated study of the
// identification (true arm with DH deviations, camera mount, map on the floor 0.75 m below the
// base), the arm moving smoothly (every joint on a sinusoid of ±2°), 24 frames rendered at
// 2430×1984 with blur 0.8 px and noise σ 2 grey levels. OpenCV runs single-threaded.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "armcal/calibration/camera_on_arm.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal::bench {

struct Sequence {
  CameraOnArm setup;
  std::vector<cv::Mat> frames;
};

inline const Sequence& sequence() {
  static const Sequence seq = [] {
    cv::setNumThreads(0);
    Sequence s;
    SimulationOptions o;
    o.nominal = phantomxReactor();
    o.camera = paperBaslerCamera();
    o.map = markerMapPreset("paper_a");
    o.poses = 1;
    o.seed = 7;
    const SimulationPlan plan = planSimulation(o);
    s.setup = {plan.truth, o.camera, o.map, o.ee_T_cam, o.base_T_map, {}};
    const MarkerMapTexture texture(o.map);
    const Eigen::VectorXd q0 = plan.samples[0].q_true;
    const int n = 24;
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd q = q0;
      for (int j = 0; j < q.size(); ++j) q[j] += 2.0 * M_PI / 180.0 * std::sin(2 * M_PI * k / n + 0.9 * j);
      RenderOptions r = o.render;
      r.noise_seed = 1000 + k;
      s.frames.push_back(renderPlanarTarget(o.camera, texture, camTMapAt(s.setup, q), r));
    }
    return s;
  }();
  return seq;
}

}  // namespace armcal::bench
