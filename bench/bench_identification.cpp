// Kinematic identification time for 40 and 200 samples (targets: < 1 s and < 5 s), the Reactor with
// the paper's camera and map, quantised joints, exact corner projections + 0.1 px noise.
// Side by side: the same solve with the readings taken as exact (no joint unknowns), and OpenCV's
// closed-form robot-world/hand-eye initialisation (all 7 methods) on the same samples.
#include <benchmark/benchmark.h>

#include <random>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace {

using namespace armcal;

struct Fixture {
  IdentificationProblem problem;
  std::vector<Pose> base_T_ee, cam_T_map;
  double joint_sigma = 0;
};

const Fixture& fixture(int n) {
  static std::map<int, Fixture> cache;  // built once per size, outside the timed loop
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  SimulationOptions o;
  o.nominal = phantomxReactor();
  o.camera = paperBaslerCamera();
  o.map = markerMapPreset("paper_a");
  o.poses = n;
  o.seed = 17;
  const SimulationPlan plan = planSimulation(o);
  Fixture f;
  f.joint_sigma = o.joint_quantum / std::sqrt(12.0);
  f.problem.nominal = o.nominal;
  f.problem.camera = o.camera;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 0.1);
  for (std::size_t i = 0; i < plan.samples.size(); ++i) {
    const auto& s = plan.samples[i];
    IdentificationSample is;
    is.name = "s" + std::to_string(i);
    is.q = s.q_read;
    is.observation = projectMap(o.map, o.camera, s.base_T_cam.inverse() * o.base_T_map);
    for (auto& q : is.observation.q_px) q += Eigen::Vector2d(noise(rng), noise(rng));
    f.base_T_ee.push_back(forwardKinematics(o.nominal, is.q));
    f.cam_T_map.push_back(estimateCamTMap(is.observation, o.camera));
    f.problem.samples.push_back(is);
  }
  const HandEyeResult he = solveHandEye(f.base_T_ee, f.cam_T_map);
  f.problem.ee_T_cam = he.best().ee_T_cam;
  f.problem.base_T_map = he.best().base_T_map;
  return cache.emplace(n, std::move(f)).first->second;
}

void BM_IdentifyNoisyReadings(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  IdentificationOptions opt;
  opt.pixel_sigma = 0.1;
  opt.joint_sigma = f.joint_sigma;
  double rms = 0;
  for (auto _ : state) {
    const IdentificationResult r = identifyKinematics(f.problem, opt);
    if (!r.converged) state.SkipWithError("did not converge");
    rms = r.rms_px;
    benchmark::DoNotOptimize(r);
  }
  state.counters["rms_px"] = rms;
}
BENCHMARK(BM_IdentifyNoisyReadings)->Arg(40)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_IdentifyExactReadings(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  IdentificationOptions opt;
  opt.pixel_sigma = 0.1;
  for (auto _ : state) {
    const IdentificationResult r = identifyKinematics(f.problem, opt);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_IdentifyExactReadings)->Arg(40)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_HandEyeOpenCvAllMethods(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const HandEyeResult he = solveHandEye(f.base_T_ee, f.cam_T_map);
    benchmark::DoNotOptimize(he);
  }
}
BENCHMARK(BM_HandEyeOpenCvAllMethods)->Arg(40)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
