// Hand-eye from robot-reported tool poses (calibration/pose_hand_eye.hpp) against simulated truth:
// exact corner projections + Gaussian pixel noise, robot poses = true poses + Gaussian pose noise.
// Both setups on a bench geometry (a 1920x1200 camera 0.45 m from the map, varied views), one
// study each against the targets and 12 studies against OpenCV's methods alone on the same data;
// the noise model's honesty; a corrupted pose named; determinism and bad input on the Reactor world
// of `armcal simulate`. The rendered end-to-end run is in
// tests/cli/test_cli_handeye.cpp.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "armcal/calibration/pose_hand_eye.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "support/pinhole_camera.hpp"

namespace armcal {
namespace {

using units::kRadPerDeg;

constexpr double kPixelSigma = 0.2;      // px
constexpr double kPositionSigma = 2e-4;  // m: 0.2 mm
constexpr double kRotationSigma = 0.02 * kRadPerDeg;

Pose noisy(const Pose& truth, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d dt, dw;
  for (int k = 0; k < 3; ++k) dt(k) = n(rng) * kPositionSigma;
  for (int k = 0; k < 3; ++k) dw(k) = n(rng) * kRotationSigma;
  Pose T = truth;
  T.translation() += dt;
  T.linear() = Eigen::AngleAxisd(dw.norm(), dw.normalized()).toRotationMatrix() * truth.linear();
  return T;
}

MapObservation observed(const MarkerMap& map, const CameraModel& cam, const Pose& cam_T_map, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, kPixelSigma);
  MapObservation obs = projectMap(map, cam, cam_T_map);
  for (auto& q : obs.q_px) {
    // Drawn in sequence (function arguments are evaluated in a compiler's own order): v, then u.
    const double dv = n(rng);
    const double du = n(rng);
    q += Eigen::Vector2d(du, dv);
  }
  return obs;
}

struct Study {
  CameraModel camera;
  Pose X_true, Z_true;
  std::vector<PoseHandEyeSample> samples;
};

/// Eye-in-hand: the camera on the Reactor's wrist, the map on the floor (the simulate world).
Study eyeInHandStudy(int poses, int held_out, std::uint64_t seed, const CameraModel& camera) {
  SimulationOptions o;
  o.nominal = phantomxReactor();
  o.camera = camera;
  o.map = markerMapPreset("paper_a");
  o.poses = poses;
  o.held_out = held_out;
  o.seed = seed;
  o.candidates = 0;
  const SimulationPlan plan = planSimulation(o);
  Study s{o.camera, o.ee_T_cam, o.base_T_map, {}};
  std::mt19937_64 rng(seed * 31 + 7);
  for (std::size_t i = 0; i < plan.samples.size(); ++i) {
    const Pose base_T_ee = plan.samples[i].base_T_cam * o.ee_T_cam.inverse();
    s.samples.push_back({"s" + std::to_string(i), noisy(base_T_ee, rng),
                         observed(o.map, o.camera, plan.samples[i].base_T_cam.inverse() * o.base_T_map, rng),
                         plan.samples[i].held_out});
  }
  return s;
}

/// A bench study, either setup: a 1920×1200 camera (fx 1800 px) sees the map (paper_a) from
/// 0.45 ± 0.05 m, turned ±30° about the map's x and y and fully about its normal, moved ±4 cm —
/// the robot pose of each view follows from the true X and Z.
Study benchStudy(HandEyeSetup setup, int poses, int held_out, std::uint64_t seed) {
  Study s;
  s.camera = test::pinholeCamera(1920, 1200, 1800);
  s.X_true = Pose::Identity();  // tool_T_cam or base_T_cam
  s.Z_true = Pose::Identity();  // base_T_map or tool_T_map
  if (setup == HandEyeSetup::kEyeInHand) {
    s.X_true.linear() = fromRollPitchYaw(1.0 * kRadPerDeg, -1.5 * kRadPerDeg, 90.0 * kRadPerDeg);
    s.X_true.translation() << 0.03, 0.0, 0.015;
    s.Z_true.linear() = fromRollPitchYaw(2.0 * kRadPerDeg, -1.0 * kRadPerDeg, 15.0 * kRadPerDeg);
    s.Z_true.translation() << 0.45, 0.05, -0.1;
  } else {
    s.X_true.linear() = fromRollPitchYaw(-2.0 * kRadPerDeg, 178.0 * kRadPerDeg, 30.0 * kRadPerDeg);
    s.X_true.translation() << 0.45, -0.1, 0.7;
    s.Z_true.linear() = fromRollPitchYaw(3.0 * kRadPerDeg, -1.0 * kRadPerDeg, 10.0 * kRadPerDeg);
    s.Z_true.translation() << -0.05, 0.04, 0.03;
  }
  const MarkerMap map = markerMapPreset("paper_a");
  const Eigen::Vector3d centre = map.extent3d().center();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (static_cast<int>(s.samples.size()) < poses + held_out) {
    Pose cam_T_map = Pose::Identity();
    // Drawn in sequence (function arguments are evaluated in a compiler's own order): yaw, pitch,
    // roll, then z, y, x.
    const double yaw = u(rng) * M_PI, pitch = u(rng) * 30 * kRadPerDeg, roll = M_PI + u(rng) * 30 * kRadPerDeg;
    cam_T_map.linear() = fromRollPitchYaw(roll, pitch, yaw);  // map facing the camera
    const double z = 0.45 + u(rng) * 0.05, y = u(rng) * 0.04, x = u(rng) * 0.04;
    cam_T_map.translation() = Eigen::Vector3d(x, y, z) - cam_T_map.linear() * centre;
    MapObservation obs = observed(map, s.camera, cam_T_map, rng);
    if (obs.markers() < 4) continue;
    const Pose base_T_tool = setup == HandEyeSetup::kEyeInHand
                                 ? Pose(s.Z_true * cam_T_map.inverse() * s.X_true.inverse())
                                 : Pose(s.X_true * cam_T_map * s.Z_true.inverse());
    const int i = static_cast<int>(s.samples.size());
    s.samples.push_back({"s" + std::to_string(i), noisy(base_T_tool, rng), obs, i >= poses});
  }
  return s;
}

PoseHandEyeOptions options(HandEyeSetup setup) {
  PoseHandEyeOptions o;
  o.setup = setup;
  o.pixel_sigma = kPixelSigma;
  o.position_sigma = kPositionSigma;
  o.rotation_sigma = kRotationSigma;
  return o;
}

double positionError(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm(); }
double angleError(const Pose& a, const Pose& b) { return rotationAngleBetween(a.linear(), b.linear()); }

/// One study's targets: X within 0.2 mm / 0.05° of the truth, σ honest, χ² ≈ 1, no suspect.
void expectTargets(const Study& s, const PoseHandEyeResult& r) {
  ASSERT_TRUE(r.converged);
  const double em = positionError(r.X, s.X_true), er = angleError(r.X, s.X_true);
  EXPECT_LT(em, 0.2e-3);
  EXPECT_LT(er, 0.05 * kRadPerDeg);
  // σ honest: the error within 4σ per axis (a loose bound for one draw, tight for a wrong σ).
  const Eigen::Vector3d dt = r.X.translation() - s.X_true.translation();
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(dt(k)), 4 * r.X_position_sigma(k)) << "axis " << k;
  EXPECT_GT(r.reduced_chi2, 0.7);
  EXPECT_LT(r.reduced_chi2, 1.3);
  EXPECT_TRUE(r.suspect_samples.empty());
}

TEST(PoseHandEye, EyeInHandMeetsTheTargets) {
  const Study s = benchStudy(HandEyeSetup::kEyeInHand, 30, 10, 3);
  const PoseHandEyeResult r = solvePoseHandEye(s.samples, s.camera, options(HandEyeSetup::kEyeInHand));
  expectTargets(s, r);
  EXPECT_LT(positionError(r.Z, s.Z_true), 1e-3);
  // Held out: predicted from the robot poses alone, the camera within a few robot σ of vision.
  EXPECT_GT(r.held_out_rms_px, 0);
  EXPECT_LT(r.held_out_gap_m, 5 * kPositionSigma);
  EXPECT_EQ(r.samples.size(), s.samples.size());
}

TEST(PoseHandEye, EyeToHandMeetsTheTargets) {
  const Study s = benchStudy(HandEyeSetup::kEyeToHand, 30, 5, 11);
  const PoseHandEyeResult r = solvePoseHandEye(s.samples, s.camera, options(HandEyeSetup::kEyeToHand));
  expectTargets(s, r);
  EXPECT_LT(positionError(r.Z, s.Z_true), 0.2e-3);
  // Solved as eye-in-hand, the same data give nonsense: the setup matters.
  const PoseHandEyeResult wrong = solvePoseHandEye(s.samples, s.camera, options(HandEyeSetup::kEyeInHand));
  EXPECT_GT(wrong.rms_px, 10 * r.rms_px);
}

/// Over many studies (seeds), the RMS error of X: refined, the consistency-chosen OpenCV start, and
/// each OpenCV method (the best of them is an oracle choice no user can make).
struct ErrorRms {
  double refined_m = 0, refined_rad = 0, start_m = 0, start_rad = 0, best_method_m = 1e9, best_method_rad = 1e9;
};

ErrorRms monteCarlo(HandEyeSetup setup, int studies) {
  ErrorRms e;
  std::map<std::string, std::pair<double, double>> per_method;
  for (int k = 0; k < studies; ++k) {
    const Study s = benchStudy(setup, 30, 0, 100 + static_cast<std::uint64_t>(k));
    const PoseHandEyeResult r = solvePoseHandEye(s.samples, s.camera, options(setup));
    EXPECT_TRUE(r.converged);
    e.refined_m += std::pow(positionError(r.X, s.X_true), 2);
    e.refined_rad += std::pow(angleError(r.X, s.X_true), 2);
    e.start_m += std::pow(positionError(r.start.best().ee_T_cam, s.X_true), 2);
    e.start_rad += std::pow(angleError(r.start.best().ee_T_cam, s.X_true), 2);
    for (const auto& m : r.start.solutions) {
      per_method[m.method].first += std::pow(positionError(m.ee_T_cam, s.X_true), 2);
      per_method[m.method].second += std::pow(angleError(m.ee_T_cam, s.X_true), 2);
    }
  }
  const auto rms = [&](double sum) { return std::sqrt(sum / studies); };
  e.refined_m = rms(e.refined_m), e.refined_rad = rms(e.refined_rad);
  e.start_m = rms(e.start_m), e.start_rad = rms(e.start_rad);
  for (const auto& [name, v] : per_method) {
    e.best_method_m = std::min(e.best_method_m, rms(v.first));
    e.best_method_rad = std::min(e.best_method_rad, rms(v.second));
  }
  return e;
}

/// Over 12 studies of 30 poses (0.2 px, 0.2 mm / 0.02°): RMS error within the targets, and no worse
/// than the best OpenCV method (measured: eye-in-hand 0.152 mm / 0.0138° against SHAH's 0.167 mm and
/// DANIILIDIS' 0.0145°; eye-to-hand 0.153 mm / 0.0171° against SHAH's 0.153 mm / 0.0179°). OpenCV's
/// best is already near what these data allow here; the "half the error" is not reached
/// (docs/handeye.md).
void expectNoWorseThanOpenCv(const ErrorRms& e) {
  EXPECT_LT(e.refined_m, 0.2e-3);
  EXPECT_LT(e.refined_rad, 0.05 * kRadPerDeg);
  EXPECT_LE(e.refined_m, e.best_method_m) << e.refined_m * 1e3 << " mm vs " << e.best_method_m * 1e3;
  EXPECT_LE(e.refined_rad, e.best_method_rad)
      << e.refined_rad / kRadPerDeg << " deg vs " << e.best_method_rad / kRadPerDeg;
}

TEST(PoseHandEye, OverManyStudiesEyeInHandIsNoWorseThanTheBestOpenCvMethod) {
  expectNoWorseThanOpenCv(monteCarlo(HandEyeSetup::kEyeInHand, 12));
}
TEST(PoseHandEye, OverManyStudiesEyeToHandIsNoWorseThanTheBestOpenCvMethod) {
  expectNoWorseThanOpenCv(monteCarlo(HandEyeSetup::kEyeToHand, 12));
}

TEST(PoseHandEye, ACorruptedPoseIsNamedAndDoesNotMoveTheResult) {
  Study s = benchStudy(HandEyeSetup::kEyeInHand, 30, 0, 5);
  s.samples[7].base_T_tool.translation().x() += 5e-3;  // a 5 mm wrong reading
  const PoseHandEyeResult r = solvePoseHandEye(s.samples, s.camera, options(HandEyeSetup::kEyeInHand));
  ASSERT_EQ(r.suspect_samples.size(), 1u);
  EXPECT_EQ(r.suspect_samples[0], "s7");
  EXPECT_LT(positionError(r.X, s.X_true), 0.3e-3);
}

TEST(PoseHandEye, IsBitIdenticalAcrossRuns) {
  const Study s = eyeInHandStudy(12, 0, 9, paperBaslerCamera());
  const PoseHandEyeResult a = solvePoseHandEye(s.samples, s.camera, options(HandEyeSetup::kEyeInHand));
  const PoseHandEyeResult b = solvePoseHandEye(s.samples, s.camera, options(HandEyeSetup::kEyeInHand));
  EXPECT_EQ(poseToRowMajor(a.X), poseToRowMajor(b.X));
  EXPECT_EQ(poseToRowMajor(a.Z), poseToRowMajor(b.Z));
}

TEST(PoseHandEye, RefusesBadInput) {
  const Study s = eyeInHandStudy(5, 0, 2, paperBaslerCamera());
  PoseHandEyeOptions o = options(HandEyeSetup::kEyeInHand);
  o.position_sigma = 0;
  EXPECT_THROW(solvePoseHandEye(s.samples, s.camera, o), InputError);
  o = options(HandEyeSetup::kEyeInHand);
  o.pixel_sigma = std::nan("");
  EXPECT_THROW(solvePoseHandEye(s.samples, s.camera, o), InputError);
  const std::vector<PoseHandEyeSample> two(s.samples.begin(), s.samples.begin() + 2);
  EXPECT_THROW(solvePoseHandEye(two, s.camera, options(HandEyeSetup::kEyeInHand)), InputError);
  std::vector<PoseHandEyeSample> blind = s.samples;
  blind[1].observation = MapObservation{};
  try {
    solvePoseHandEye(blind, s.camera, options(HandEyeSetup::kEyeInHand));
    FAIL() << "a sample without markers was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'s1'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armcal
