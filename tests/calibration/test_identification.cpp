// Kinematic identification against simulated truth (exact corner projections + pixel noise, joint
// readings quantised like AX-12 servos), the identifiability analysis, the derivatives, hand-eye,
// pose selection and the failure modes. The rendered end-to-end run is in tests/cli.
#include <gtest/gtest.h>

#include <random>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/pose_selection.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct World {
  SimulationOptions options;
  SimulationPlan plan;
};

World makeWorld(int poses, int held_out, std::uint64_t seed) {
  World w;
  w.options.nominal = phantomxReactor();
  w.options.camera = paperBaslerCamera();
  w.options.map = markerMapPreset("paper_a");
  w.options.poses = poses;
  w.options.held_out = held_out;
  w.options.seed = seed;
  w.plan = planSimulation(w.options);
  return w;
}

/// Exact projections of the visible corners at the TRUE joint angles plus Gaussian pixel noise,
/// paired with the quantised READINGS: what a perfect detector with σ px noise would give.
std::vector<IdentificationSample> observe(const World& w, bool held_out, double sigma_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma_px);
  std::vector<IdentificationSample> out;
  for (std::size_t i = 0; i < w.plan.samples.size(); ++i) {
    const auto& s = w.plan.samples[i];
    if (s.held_out != held_out) continue;
    IdentificationSample is;
    is.name = "s" + std::to_string(i);
    is.q = s.q_read;
    is.observation = projectMap(w.options.map, w.options.camera, s.base_T_cam.inverse() * w.options.base_T_map);
    for (auto& q : is.observation.q_px) q += Eigen::Vector2d(n(rng), n(rng));
    out.push_back(is);
  }
  return out;
}

IdentificationProblem problemFor(const World& w, const std::vector<IdentificationSample>& samples) {
  IdentificationProblem p;
  p.nominal = w.options.nominal;
  p.camera = w.options.camera;
  p.samples = samples;
  std::vector<Pose> base_T_ee, cam_T_map;
  for (const auto& s : samples) {
    base_T_ee.push_back(forwardKinematics(p.nominal, s.q));
    cam_T_map.push_back(estimateCamTMap(s.observation, p.camera));
  }
  const HandEyeResult he = solveHandEye(base_T_ee, cam_T_map);
  p.ee_T_cam = he.best().ee_T_cam;
  p.base_T_map = he.best().base_T_map;
  return p;
}

const IdentifiedParameter& param(const IdentificationResult& r, const std::string& name) {
  for (const auto& p : r.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

Pose dhRow(const DhJoint& j) {
  Pose T = Pose::Identity();
  T.matrix() = dhJointTransform<double>(DhConvention::kStandard, j.theta_offset, j.b, j.a, j.alpha).matrix();
  return T;
}

TEST(Identification, RecoversTheTrueArmFromQuantisedReadings) {
  const World w = makeWorld(40, 20, 7);
  const auto cal = observe(w, false, 0.1, 11);
  const auto held = observe(w, true, 0.1, 12);
  const IdentificationProblem p = problemFor(w, cal);
  IdentificationOptions opt;
  opt.pixel_sigma = 0.1;
  opt.joint_sigma = w.options.joint_quantum / std::sqrt(12.0);
  const IdentificationResult r = identifyKinematics(p, opt);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.rms_px, 0.3);

  // Identifiability: exactly these are held fixed, each absorbed where the geometry says.
  std::map<std::string, std::string> fixed;
  for (const auto& q : r.parameters)
    if (!q.estimated) fixed[q.name] = q.absorbed_into;
  const std::vector<std::string> expect_fixed = {"q1.b", "q1.theta_offset", "q3.b", "q4.b",
                                                 "q5.a", "q5.alpha", "q5.b", "q5.theta_offset"};
  std::vector<std::string> got;
  for (const auto& [k, v] : fixed) got.push_back(k);
  EXPECT_EQ(got, expect_fixed);
  EXPECT_NE(fixed["q1.theta_offset"].find("base_T_map.rz"), std::string::npos) << fixed["q1.theta_offset"];
  EXPECT_NE(fixed["q1.b"].find("base_T_map.z"), std::string::npos) << fixed["q1.b"];
  EXPECT_NE(fixed["q3.b"].find("q2.b"), std::string::npos) << fixed["q3.b"];
  EXPECT_NE(fixed["q5.theta_offset"].find("ee_T_cam.rz"), std::string::npos) << fixed["q5.theta_offset"];
  EXPECT_EQ(r.estimated_count, 24u);
  EXPECT_GT(r.observability.o1, 0);
  EXPECT_TRUE(std::isfinite(r.observability.condition_number));

  // Identifiable DH parameters against the truth: directly, and b2 against b2+b3+b4 (parallel axes).
  const RobotModel& t = w.plan.truth;
  const RobotModel& nom = w.options.nominal;
  for (int i : {1, 2, 3}) {  // joints 2..4: theta offsets
    const std::string j = "q" + std::to_string(i + 1);
    EXPECT_NEAR(param(r, j + ".theta_offset").estimate, t.joints[i].theta_offset, 0.05 * kDeg) << j;
  }
  for (int i : {0, 1, 2, 3}) {
    const std::string j = "q" + std::to_string(i + 1);
    EXPECT_NEAR(param(r, j + ".a").estimate, t.joints[i].a, 0.2e-3) << j;
    EXPECT_NEAR(param(r, j + ".alpha").estimate, t.joints[i].alpha, 0.05 * kDeg) << j;
  }
  const double b_sum_true = t.joints[1].b + (t.joints[2].b - nom.joints[2].b) + (t.joints[3].b - nom.joints[3].b);
  EXPECT_NEAR(param(r, "q2.b").estimate, b_sum_true, 0.2e-3);

  // base_T_map absorbs joint 1's theta offset and b: base_T_map_eq = (Rz(Δθ1)·Tz(Δb1))⁻¹·base_T_map.
  Pose D = Pose::Identity();
  D.linear() = Eigen::AngleAxisd(t.joints[0].theta_offset - nom.joints[0].theta_offset, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  D.translation() = Eigen::Vector3d(0, 0, t.joints[0].b - nom.joints[0].b);
  const Pose map_eq = D.inverse() * w.options.base_T_map;
  // The two poses are the weakest-determined unknowns (σ ≈ 0.1–0.3 mm, 0.005–0.02° here: the
  // map distance and the camera roll); they are checked at 0.5 mm / 0.1°, and against their σ.
  EXPECT_LT((r.base_T_map.translation() - map_eq.translation()).norm(), 0.5e-3);
  EXPECT_LT(rotationAngleBetween(r.base_T_map.linear(), map_eq.linear()), 0.1 * kDeg);
  for (int k = 0; k < 3; ++k) {
    const char* axis[] = {"x", "y", "z"};
    const auto& pm = param(r, std::string("base_T_map.") + axis[k]);
    EXPECT_LT(std::abs(pm.estimate - map_eq.translation()(k)), 4 * pm.sigma + 1e-5) << pm.name;
    const auto& pe = param(r, std::string("ee_T_cam.") + axis[k]);
    EXPECT_LT(std::abs(pe.estimate - (dhRow(nom.joints[4]).inverse() * dhRow(t.joints[4]) * w.options.ee_T_cam).translation()(k)),
              4 * pe.sigma + 1e-5) << pe.name;
  }
  // ee_T_cam absorbs joint 5's row: ee_T_cam_eq = row5(nominal)⁻¹ · row5(true) · ee_T_cam.
  const Pose ee_eq = dhRow(nom.joints[4]).inverse() * dhRow(t.joints[4]) * w.options.ee_T_cam;
  EXPECT_LT((r.ee_T_cam.translation() - ee_eq.translation()).norm(), 0.5e-3);
  EXPECT_LT(rotationAngleBetween(r.ee_T_cam.linear(), ee_eq.linear()), 0.1 * kDeg);

  // Held-out camera positions: calibrated ≤ 1.25 × the quantisation floor, ≥ 4× better than nominal.
  std::vector<Eigen::VectorXd> q;
  std::vector<Pose> ref;
  for (const auto& s : w.plan.samples) {
    if (!s.held_out) continue;
    q.push_back(s.q_read);
    ref.push_back(w.options.base_T_map.inverse() * s.base_T_cam);
  }
  const PoseErrors cal_err = predictionErrors(r.model, r.ee_T_cam, r.base_T_map, q, ref);
  const PoseErrors nom_err = predictionErrors(nom, p.ee_T_cam, p.base_T_map, q, ref);
  const PoseErrors floor = predictionErrors(t, w.options.ee_T_cam, w.options.base_T_map, q, ref);
  EXPECT_NEAR(floor.mean_position_m(), w.plan.floor_mean_m, 1e-9);
  EXPECT_GT(w.plan.floor_mean_m, 0.2e-3);
  EXPECT_LE(cal_err.mean_position_m(), 1.25 * w.plan.floor_mean_m)
      << "calibrated " << cal_err.mean_position_m() * 1e3 << " mm, floor " << w.plan.floor_mean_m * 1e3 << " mm";
  EXPECT_GE(nom_err.mean_position_m(), 4 * cal_err.mean_position_m())
      << "nominal " << nom_err.mean_position_m() * 1e3 << " mm";
  // σ are meaningful: positive and small against the tolerances.
  EXPECT_GT(param(r, "q2.a").sigma, 0);
  EXPECT_LT(param(r, "q2.a").sigma, 0.2e-3);
  // Held-out reprojection at the readings: the readings' quantisation dominates (~17 px with this
  // narrow lens); the calibrated model comes within 25 % of the true model there, nominal does not.
  const double true_rms = reprojectionRms(t, w.options.camera, w.options.ee_T_cam, w.options.base_T_map, held);
  EXPECT_LT(reprojectionRms(r.model, r.camera, r.ee_T_cam, r.base_T_map, held), 1.25 * true_rms);
  EXPECT_GT(reprojectionRms(nom, w.options.camera, p.ee_T_cam, p.base_T_map, held), 2 * true_rms);
}

TEST(Identification, AutodiffJacobianMatchesFiniteDifferencesOfTheDoubleKinematics) {
  const World w = makeWorld(3, 0, 3);
  const auto samples = observe(w, false, 0.0, 1);
  const RobotModel& model = w.plan.truth;
  std::vector<std::string> names;
  const Eigen::MatrixXd J = scaledJacobian(model, w.options.camera, w.options.ee_T_cam, w.options.base_T_map, samples,
                                           false, &names);
  auto residuals = [&](const RobotModel& m) {
    std::vector<double> r;
    for (const auto& s : samples) {
      const Pose cam_T_map = (forwardKinematics(m, s.q) * w.options.ee_T_cam).inverse() * w.options.base_T_map;
      for (std::size_t k = 0; k < s.observation.q_px.size(); ++k) {
        const Eigen::Vector2d px = w.options.camera.project(cam_T_map * s.observation.map_p[k]);
        r.push_back(px.x() - s.observation.q_px[k].x());
        r.push_back(px.y() - s.observation.q_px[k].y());
      }
    }
    return r;
  };
  const std::vector<double> dh = model.dhParameters();
  for (std::size_t c = 0; c < dh.size(); ++c) {
    const double h = 1e-6;
    RobotModel plus = model, minus = model;
    std::vector<double> dp = dh, dm = dh;
    dp[c] += h;
    dm[c] -= h;
    plus.setDhParameters(dp);
    minus.setDhParameters(dm);
    const auto rp = residuals(plus), rm = residuals(minus);
    ASSERT_EQ(static_cast<Eigen::Index>(rp.size()), J.rows());
    for (std::size_t i = 0; i < rp.size(); ++i) {
      const double numeric = (rp[i] - rm[i]) / (2 * h) * 1e-3;  // scaled: per mm / mrad
      EXPECT_NEAR(J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)), numeric,
                  1e-4 * (1 + std::abs(numeric)))
          << names[c] << " row " << i;
    }
  }
}

TEST(Identification, TooFewSamplesSaysHowManyAreNeeded) {
  const World w = makeWorld(5, 0, 5);
  const IdentificationProblem p = problemFor(w, observe(w, false, 0.1, 1));
  try {
    identifyKinematics(p, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("5 given, at least " + std::to_string(minimumSamples(32)) + " needed"), std::string::npos) << msg;
  }
}

TEST(Identification, JointVectorLengthMismatchNamesTheSample) {
  const World w = makeWorld(12, 0, 5);
  IdentificationProblem p = problemFor(w, observe(w, false, 0.1, 1));
  p.samples[3].q.conservativeResize(4);
  try {
    identifyKinematics(p, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 's3': expected 5 joint values"), std::string::npos) << e.what();
  }
}

TEST(Identification, IterationLimitReportsNoConvergence) {
  const World w = makeWorld(12, 0, 5);
  const IdentificationProblem p = problemFor(w, observe(w, false, 0.1, 1));
  IdentificationOptions o;
  o.max_iterations = 1;
  const IdentificationResult r = identifyKinematics(p, o);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
}

TEST(Identification, CrossValidationPredictsLeftOutSamples) {
  const World w = makeWorld(30, 0, 9);
  const IdentificationProblem p = problemFor(w, observe(w, false, 0.1, 2));
  IdentificationOptions opt;
  opt.pixel_sigma = 0.1;
  opt.joint_sigma = w.options.joint_quantum / std::sqrt(12.0);
  const CrossValidation cv = crossValidate(p, opt, 3);
  EXPECT_EQ(cv.failed_folds, 0);
  ASSERT_EQ(cv.fold_rms_px.size(), 3u);
  const IdentificationResult full = identifyKinematics(p, opt);
  // Left-out samples are predicted nearly as well as the TRUE model predicts them from the same
  // quantised readings (the floor), and far better than the nominal model.
  const double true_rms = reprojectionRms(w.plan.truth, w.options.camera, w.options.ee_T_cam, w.options.base_T_map,
                                          p.samples);
  EXPECT_LT(cv.rms_px, 1.3 * true_rms);
  EXPECT_GT(full.initial_rms_px, 2 * cv.rms_px);
  EXPECT_LT(cv.mean_position_m, 2e-3);
}

TEST(HandEye, AllMethodsRecoverExactTransforms) {
  const World w = makeWorld(15, 0, 21);
  std::vector<Pose> base_T_ee, cam_T_map;
  for (const auto& s : w.plan.samples) {
    base_T_ee.push_back(forwardKinematics(w.plan.truth, s.q_true));
    cam_T_map.push_back(s.base_T_cam.inverse() * w.options.base_T_map);
  }
  const HandEyeResult he = solveHandEye(base_T_ee, cam_T_map);
  ASSERT_EQ(he.solutions.size(), 7u);
  for (const auto& s : he.solutions) {
    ASSERT_TRUE(s.valid) << s.method;
    EXPECT_LT((s.ee_T_cam.translation() - w.options.ee_T_cam.translation()).norm(), 1e-5) << s.method;
    EXPECT_LT(rotationAngleBetween(s.ee_T_cam.linear(), w.options.ee_T_cam.linear()), 1e-5) << s.method;
    EXPECT_LT((s.base_T_map.translation() - w.options.base_T_map.translation()).norm(), 1e-5) << s.method;
    EXPECT_LT(s.rms_position, 1e-5) << s.method;
  }
  EXPECT_LT(he.ee_T_cam_spread_m, 2e-5);
  EXPECT_THROW(solveHandEye({base_T_ee[0], base_T_ee[1]}, {cam_T_map[0], cam_T_map[1]}), InputError);
}

TEST(PoseSelection, GreedyExchangeBeatsRandomSubsets) {
  SimulationOptions o;
  o.nominal = phantomxReactor();
  o.camera = paperBaslerCamera();
  o.map = markerMapPreset("paper_a");
  std::mt19937_64 rng(4);
  const auto cand = sampleVisibleConfigurations(o.nominal, o.camera, o.map, o.ee_T_cam, o.base_T_map, o.view, 200,
                                                rng, 5000000);
  ASSERT_EQ(cand.size(), 200u);
  PoseSelectionOptions so;
  so.count = 20;
  so.pixel_sigma = 1.0;  // unit weights: O1 is then exactly the SVD form checked below
  const PoseSelection sel = selectPoses(o.nominal, o.camera, o.map, o.ee_T_cam, o.base_T_map, cand, so);
  ASSERT_EQ(sel.chosen.size(), 20u);
  EXPECT_EQ(std::set<std::size_t>(sel.chosen.begin(), sel.chosen.end()).size(), 20u);
  EXPECT_EQ(sel.parameters.size(), 24u);
  EXPECT_GT(sel.o1, 1.1 * sel.random_o1_mean);
  // O1 computed independently by SVD of the chosen set's stacked Jacobian agrees.
  std::vector<IdentificationSample> chosen;
  for (std::size_t i : sel.chosen) {
    IdentificationSample s;
    s.q = cand[i];
    s.observation = projectMap(o.map, o.camera, baseTCam(o.nominal, s.q, o.ee_T_cam).inverse() * o.base_T_map);
    chosen.push_back(s);
  }
  std::vector<std::string> names;
  const Eigen::MatrixXd J = scaledJacobian(o.nominal, o.camera, o.ee_T_cam, o.base_T_map, chosen, false, &names);
  Eigen::MatrixXd Jk(J.rows(), 0);
  std::vector<std::string> kept;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (std::find(sel.parameters.begin(), sel.parameters.end(), names[k]) == sel.parameters.end()) continue;
    Jk.conservativeResize(Eigen::NoChange, Jk.cols() + 1);
    Jk.col(Jk.cols() - 1) = J.col(static_cast<Eigen::Index>(k));
    kept.push_back(names[k]);
  }
  EXPECT_NEAR(observability(Jk, kept, chosen.size()).o1 / sel.o1, 1.0, 1e-6);
}

}  // namespace
}  // namespace armcal
