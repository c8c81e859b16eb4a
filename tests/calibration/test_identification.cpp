// Kinematic identification against simulated truth (exact corner projections + pixel noise, joint
// readings quantised like AX-12 servos), the identifiability analysis, the derivatives, hand-eye,
// pose selection and the failure modes. The rendered end-to-end run is in tests/cli.
#include <gtest/gtest.h>

#include <numeric>

#include <random>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/pose_selection.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "support/lens_cameras.hpp"

namespace armcal {
namespace {

using armcal::units::kRadPerDeg;

struct World {
  SimulationOptions options;
  SimulationPlan plan;
};

/// candidates > poses: calibration samples planned by O1 among that many (the default);
/// 0: random (the small worlds of the derivative and failure tests).
World makeWorld(int poses, int held_out, std::uint64_t seed, int candidates = 400,
                const CameraModel& camera = paperBaslerCamera()) {
  World w;
  w.options.nominal = phantomxReactor();
  w.options.camera = camera;
  w.options.map = markerMapPreset("paper_a");
  w.options.poses = poses;
  w.options.held_out = held_out;
  w.options.seed = seed;
  w.options.candidates = candidates;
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

/// The truth in the identifiable parametrisation: the same solver on exact corners at the TRUE
/// joint angles, the unidentifiable parameters held at nominal (as `armcal identify` reports it).
IdentificationResult identifiableTruth(const World& w, const IdentificationProblem& p) {
  IdentificationProblem exact = p;
  exact.samples.clear();
  for (std::size_t i = 0; i < w.plan.samples.size(); ++i) {
    const auto& s = w.plan.samples[i];
    if (s.held_out) continue;
    IdentificationSample is;
    is.name = "s" + std::to_string(i);
    is.q = s.q_true;
    is.observation = projectMap(w.options.map, w.options.camera, s.base_T_cam.inverse() * w.options.base_T_map);
    exact.samples.push_back(is);
  }
  IdentificationOptions o;
  o.loss = RobustLoss::kNone;
  return identifyKinematics(exact, o);
}

TEST(Identification, RecoversTheTrueArmFromQuantisedReadings) {
  const World w = makeWorld(40, 20, 7);  // calibration samples planned by O1 (the simulator's default)
  ASSERT_GT(w.plan.planned_o1, 0);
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
                                                 "q5.a", "q5.alpha",        "q5.b", "q5.theta_offset"};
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

  // The identifiable truth, itself checked against closed forms: a, α and θ2..θ4 are the raw truth,
  // b2 carries b2+b3+b4 (parallel axes), base_T_map absorbs joint 1's θ offset and b
  // ((Rz(Δθ1)·Tz(Δb1))⁻¹·base_T_map), ee_T_cam absorbs joint 5's row (row5(nominal)⁻¹·row5(true)·ee_T_cam).
  const IdentificationResult tr = identifiableTruth(w, p);
  ASSERT_TRUE(tr.converged) << tr.message;
  EXPECT_LT(tr.rms_px, 0.01);  // the held parameters absorb the truth up to the axes' non-parallelism
  const RobotModel& t = w.plan.truth;
  const RobotModel& nom = w.options.nominal;
  // (Exact up to the true axes' slight non-parallelism: within 6 % of the targets.)
  const double lt = 1e-5, at = 5e-5;
  for (int i = 0; i < 4; ++i) {
    const std::string j = "q" + std::to_string(i + 1);
    EXPECT_NEAR(param(tr, j + ".a").estimate, t.joints[i].a, lt) << j;
    EXPECT_NEAR(param(tr, j + ".alpha").estimate, t.joints[i].alpha, at) << j;
    if (i > 0) {
      EXPECT_NEAR(param(tr, j + ".theta_offset").estimate, t.joints[i].theta_offset, at) << j;
    }
  }
  EXPECT_NEAR(param(tr, "q2.b").estimate,
              t.joints[1].b + (t.joints[2].b - nom.joints[2].b) + (t.joints[3].b - nom.joints[3].b), lt);
  Pose D = Pose::Identity();
  D.linear() = Eigen::AngleAxisd(t.joints[0].theta_offset - nom.joints[0].theta_offset, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  D.translation() = Eigen::Vector3d(0, 0, t.joints[0].b - nom.joints[0].b);
  const Pose map_eq = D.inverse() * w.options.base_T_map;
  const Pose ee_eq = dhRow(nom.joints[4]).inverse() * dhRow(t.joints[4]) * w.options.ee_T_cam;
  EXPECT_LT((tr.base_T_map.translation() - map_eq.translation()).norm(), lt);
  EXPECT_LT(rotationAngleBetween(tr.base_T_map.linear(), map_eq.linear()), at);
  EXPECT_LT((tr.ee_T_cam.translation() - ee_eq.translation()).norm(), lt);
  EXPECT_LT(rotationAngleBetween(tr.ee_T_cam.linear(), ee_eq.linear()), at);

  // Every parameter the analysis calls identified to the target (3σ ≤ 0.2 mm / 0.05°) is within
  // 0.2 mm / 0.05° of the truth; every estimate is within 4σ (σ honest); and in target units
  // the error with its weakly identifiable components removed is within the target.
  const std::vector<std::string>& names = r.covariance_names;
  const Eigen::Index L = static_cast<Eigen::Index>(names.size());
  ASSERT_EQ(L, 24);
  ASSERT_EQ(r.covariance.rows(), L);
  Eigen::VectorXd e_target(L);
  int within = 0;
  for (Eigen::Index k = 0; k < L; ++k) {
    const IdentifiedParameter& pe = param(r, names[static_cast<std::size_t>(k)]);
    const double err = pe.estimate - param(tr, pe.name).estimate;
    e_target(k) = err / pe.target;
    EXPECT_NEAR(std::sqrt(r.covariance(k, k)), pe.sigma, 0.02 * pe.sigma) << pe.name;
    EXPECT_LT(std::abs(err), 4 * pe.sigma) << pe.name;
    if (pe.within_target) {
      ++within;
      EXPECT_LE(std::abs(err), pe.target) << pe.name << ": error " << err << ", sigma " << pe.sigma;
    } else {
      ASSERT_GE(pe.weak_direction, 0) << pe.name;
      EXPECT_LT(pe.weak_direction, static_cast<int>(r.weak_directions.size()));
    }
  }
  EXPECT_GE(within, 12) << "most parameters are identified to the target";
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(L, L);
  for (const WeakDirection& wd : r.weak_directions) {
    EXPECT_GT(3 * wd.sigma_target, 1.0);
    EXPECT_NEAR(wd.direction.norm(), 1.0, 1e-9);
    EXPECT_LT(std::abs(wd.direction.dot(e_target)), 4 * wd.sigma_target) << wd.description;
    P -= wd.direction * wd.direction.transpose();
  }
  const Eigen::VectorXd e_good = P * e_target;
  for (Eigen::Index k = 0; k < L; ++k) EXPECT_LE(std::abs(e_good(k)), 1.0) << names[static_cast<std::size_t>(k)];
  // The weakest combination is the camera's stand-off against the map's height (both along the
  // mostly vertical line of sight), named as such.
  ASSERT_FALSE(r.weak_directions.empty());
  const std::string& weakest = r.weak_directions[0].description;
  EXPECT_NE(weakest.find("ee_T_cam.z"), std::string::npos) << weakest;
  EXPECT_NE(weakest.find("base_T_map.z"), std::string::npos) << weakest;
  EXPECT_FALSE(param(r, "ee_T_cam.z").within_target);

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
  // Held-out reprojection at the readings: the readings' quantisation dominates (~17 px with this
  // narrow lens); the calibrated model comes within 25 % of the true model there, nominal does not.
  const double true_rms = reprojectionRms(t, w.options.camera, w.options.ee_T_cam, w.options.base_T_map, held);
  EXPECT_LT(reprojectionRms(r.model, r.camera, r.ee_T_cam, r.base_T_map, held), 1.25 * true_rms);
  EXPECT_GT(reprojectionRms(nom, w.options.camera, p.ee_T_cam, p.base_T_map, held), 2 * true_rms);
}

TEST(Identification, AutodiffJacobianMatchesFiniteDifferencesOfTheDoubleKinematics) {
  const World w = makeWorld(3, 0, 3, 0);
  const auto samples = observe(w, false, 0.0, 1);
  const RobotModel& model = w.plan.truth;
  std::vector<std::string> names;
  const Eigen::MatrixXd J =
      scaledJacobian(model, w.options.camera, w.options.ee_T_cam, w.options.base_T_map, samples, false, &names);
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
  const World w = makeWorld(5, 0, 5, 0);
  const IdentificationProblem p = problemFor(w, observe(w, false, 0.1, 1));
  try {
    identifyKinematics(p, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("5 given, at least " + std::to_string(minimumSamples(32)) + " needed"), std::string::npos)
        << msg;
  }
}

TEST(Identification, JointVectorLengthMismatchNamesTheSample) {
  const World w = makeWorld(12, 0, 5, 0);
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
  const World w = makeWorld(12, 0, 5, 0);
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
  const double true_rms =
      reprojectionRms(w.plan.truth, w.options.camera, w.options.ee_T_cam, w.options.base_T_map, p.samples);
  EXPECT_LT(cv.rms_px, 1.3 * true_rms);
  EXPECT_GT(full.initial_rms_px, 2 * cv.rms_px);
  EXPECT_LT(cv.mean_position_m, 2e-3);
  // What the reading noise alone gives (σ_q propagated through each fold's model) is what the true
  // model's error at the quantised readings actually is, within the spread of 30 samples.
  EXPECT_GT(cv.expected_rms_px, 0.7 * true_rms) << cv.expected_rms_px << " vs " << true_rms;
  EXPECT_LT(cv.expected_rms_px, 1.3 * true_rms) << cv.expected_rms_px << " vs " << true_rms;
  opt.joint_sigma = 0;
  EXPECT_EQ(crossValidate(p, opt, 3).expected_rms_px, 0.0) << "readings taken as exact";
}

TEST(HandEye, AllMethodsRecoverExactTransforms) {
  const World w = makeWorld(15, 0, 21, 0);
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
  for (const auto& s : he.solutions) EXPECT_TRUE(s.consistent) << s.method;
  EXPECT_EQ(he.inconsistentMethods(), "");
  EXPECT_THROW(solveHandEye({base_T_ee[0], base_T_ee[1]}, {cam_T_map[0], cam_T_map[1]}), InputError);
}

// With the nominal model (mm of model error) and quantised readings the methods disagree; those
// whose consistency RMS is above 1.25x the best's are marked inconsistent, and the spread is the
// largest pairwise distance among the others only (recomputed here).
TEST(HandEye, InconsistentMethodsAreMarkedAndLeftOutOfTheSpread) {
  const World w = makeWorld(30, 0, 9);
  std::vector<Pose> base_T_ee, cam_T_map;
  for (const auto& s : w.plan.samples) {
    base_T_ee.push_back(forwardKinematics(w.options.nominal, s.q_read));
    cam_T_map.push_back(s.base_T_cam.inverse() * w.options.base_T_map);
  }
  const HandEyeResult he = solveHandEye(base_T_ee, cam_T_map);
  double best_p = 1e300, best_r = 1e300;
  for (const auto& s : he.solutions) {
    if (!s.valid) continue;
    best_p = std::min(best_p, s.rms_position);
    best_r = std::min(best_r, s.rms_rotation);
  }
  std::string names;
  double spread = 0;
  for (const auto& a : he.solutions) {
    const bool want =
        a.valid && a.rms_position <= std::max(1.25 * best_p, 1e-4) && a.rms_rotation <= std::max(1.25 * best_r, 1e-4);
    EXPECT_EQ(a.consistent, want) << a.method;
    if (a.valid && !want) names += (names.empty() ? "" : ", ") + a.method;
    for (const auto& b : he.solutions) {
      if (a.consistent && b.consistent)
        spread = std::max(spread, (a.ee_T_cam.translation() - b.ee_T_cam.translation()).norm());
    }
  }
  EXPECT_EQ(he.inconsistentMethods(), names);
  EXPECT_EQ(he.ee_T_cam_spread_m, spread);
  EXPECT_TRUE(he.best().consistent);
  EXPECT_GT(best_p, 1e-4) << "the model error must put the methods above the floor for this test to mean something";
}

/// The Reactor, the paper's camera and map A in the simulator's layout.
SimulationOptions reactorPaperLayout() {
  SimulationOptions o;
  o.nominal = phantomxReactor();
  o.camera = paperBaslerCamera();
  o.map = markerMapPreset("paper_a");
  return o;
}

TEST(PoseSelection, GreedyExchangeBeatsRandomSubsets) {
  const SimulationOptions o = reactorPaperLayout();
  std::mt19937_64 rng(4);
  const auto cand =
      sampleVisibleConfigurations(o.nominal, o.camera, o.map, o.ee_T_cam, o.base_T_map, o.view, 200, rng, 5000000);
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

TEST(PoseSelection, ReportsProgressThroughItsCallbackAndChoosesTheSame) {
  const SimulationOptions o = reactorPaperLayout();
  std::mt19937_64 rng(4);
  std::vector<std::size_t> found;
  const auto cand =
      sampleVisibleConfigurations(o.nominal, o.camera, o.map, o.ee_T_cam, o.base_T_map, o.view, 60, rng, 5000000,
                                  nullptr, [&](std::size_t done, std::size_t total, const std::string&) {
                                    EXPECT_EQ(total, 60u);
                                    found.push_back(done);
                                  });
  ASSERT_EQ(cand.size(), 60u);
  std::vector<std::size_t> expected_found(60);
  std::iota(expected_found.begin(), expected_found.end(), std::size_t{1});
  EXPECT_EQ(found, expected_found);
  PoseSelectionOptions so;
  so.count = 10;
  const PoseSelection plain = selectPoses(o.nominal, o.camera, o.map, o.ee_T_cam, o.base_T_map, cand, so);
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  std::vector<std::string> whats;
  so.progress = [&](std::size_t done, std::size_t total, const std::string& what) {
    calls.emplace_back(done, total);
    whats.push_back(what);
  };
  const PoseSelection reported = selectPoses(o.nominal, o.camera, o.map, o.ee_T_cam, o.base_T_map, cand, so);
  EXPECT_EQ(reported.chosen, plain.chosen);
  EXPECT_EQ(reported.o1, plain.o1);
  const std::size_t total = 60 + 10 * (1 + static_cast<std::size_t>(so.exchange_passes));
  ASSERT_GE(calls.size(), 70u);  // every Jacobian and greedy choice, then the exchanges
  for (std::size_t k = 0; k < calls.size(); ++k) {
    EXPECT_EQ(calls[k].second, total) << k;
    if (k > 0) {
      EXPECT_GT(calls[k].first, calls[k - 1].first) << k;
    }
  }
  EXPECT_EQ(calls.back().first, total);
  EXPECT_EQ(whats.front(), "Jacobian of candidate 1 of 60");
  EXPECT_EQ(whats[60], "greedy choice 1 of 10");
}

}  // namespace
}  // namespace armcal

namespace armcal {
namespace {

double maxDeviationInSigma(const IdentificationResult& a, const IdentificationResult& ref) {
  double worst = 0;
  for (std::size_t k = 0; k < ref.parameters.size(); ++k) {
    if (!ref.parameters[k].estimated) continue;
    worst = std::max(worst, std::abs(a.parameters[k].estimate - ref.parameters[k].estimate) / ref.parameters[k].sigma);
  }
  return worst;
}

IdentificationOptions noisyReadings(const World& w, double pixel_sigma) {
  IdentificationOptions o;
  o.pixel_sigma = pixel_sigma;
  o.joint_sigma = w.options.joint_quantum / std::sqrt(12.0);
  return o;
}

TEST(Identification, FixedParameterStaysAtItsValue) {
  const World w = makeWorld(24, 0, 13, 0);
  const IdentificationProblem p = problemFor(w, observe(w, false, 0.1, 3));
  IdentificationOptions o = noisyReadings(w, 0.1);
  o.fixed = {"q2.a", "ee_T_cam.ry"};
  const IdentificationResult r = identifyKinematics(p, o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.estimated_count, 22u);
  const IdentifiedParameter& a2 = param(r, "q2.a");
  EXPECT_FALSE(a2.estimated);
  EXPECT_EQ(a2.reason, "fixed by user");
  EXPECT_EQ(a2.estimate, w.options.nominal.joints[1].a);  // exactly the start value
  EXPECT_EQ(r.model.joints[1].a, w.options.nominal.joints[1].a);
  EXPECT_EQ(param(r, "ee_T_cam.ry").estimate, 0.0);  // the rotation increment stays 0
  EXPECT_EQ(std::count(r.covariance_names.begin(), r.covariance_names.end(), "q2.a"), 0);
  // Others still move: the true a3 differs from nominal by up to 2 mm.
  EXPECT_NE(param(r, "q3.a").estimate, w.options.nominal.joints[2].a);
  o.fixed = {"q2.length"};
  EXPECT_THROW(identifyKinematics(p, o), InputError);
}

/// Identifies the study of `camera` from intrinsics off by (+0.4 %, −0.3 %, +shift, −shift), with
/// and without --refine-intrinsics; expects fx, fy, cx, cy back within 4σ and 4× closer than the
/// start. Returns the refined result.
IdentificationResult expectIntrinsicsRecovered(const CameraModel& camera, std::uint64_t seed, double shift_px) {
  const World w = makeWorld(40, 0, seed, 400, camera);
  IdentificationProblem p = problemFor(w, observe(w, false, 0.1, static_cast<unsigned>(seed)));
  const CameraModel truth = w.options.camera;
  p.camera.fx *= 1.004;
  p.camera.fy *= 0.997;
  p.camera.cx += shift_px;
  p.camera.cy -= shift_px;
  IdentificationOptions o = noisyReadings(w, 0.1);
  const IdentificationResult off = identifyKinematics(p, o);
  o.refine_intrinsics = true;
  const IdentificationResult r = identifyKinematics(p, o);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.estimated_count, 28u);
  EXPECT_LT(r.rms_px, off.rms_px);
  const double start[4] = {p.camera.fx, p.camera.fy, p.camera.cx, p.camera.cy};
  const double want[4] = {truth.fx, truth.fy, truth.cx, truth.cy};
  const double got[4] = {r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy};
  const char* name[4] = {"fx", "fy", "cx", "cy"};
  for (int k = 0; k < 4; ++k) {
    const IdentifiedParameter& pk = param(r, name[k]);
    EXPECT_TRUE(pk.estimated) << name[k];
    EXPECT_EQ(pk.estimate, got[k]);
    EXPECT_LT(std::abs(got[k] - want[k]), 4 * pk.sigma) << name[k] << " sigma " << pk.sigma;
    EXPECT_LT(std::abs(got[k] - want[k]), 0.25 * std::abs(start[k] - want[k])) << name[k];
  }
  return r;
}

TEST(Identification, RefineIntrinsicsRecoversPerturbedIntrinsics) {
  expectIntrinsicsRecovered(paperBaslerCamera(), 17, 20);
}

// The same through a 120° fisheye (equidistant) lens: the intrinsics enter the cost through the
// fisheye projection, so refining them recovers the truth just as with the Brown lens; a cost that
// ignored the lens model would leave residuals of tens of pixels.
TEST(Identification, RefineIntrinsicsThroughAFisheyeLens) {
  const IdentificationResult r = expectIntrinsicsRecovered(test::fisheyeCamera(), 23, 6);
  EXPECT_EQ(r.camera.lens, LensModel::kFisheye);
  EXPECT_EQ(r.camera.coefficients(), test::fisheyeCamera().coefficients()) << "only fx, fy, cx, cy are refined";
  EXPECT_LT(r.rms_px, 0.2) << "0.1 px of noise";
}

TEST(Identification, CauchyLossDownWeightsAGrosslyWrongSample) {
  const World w = makeWorld(40, 0, 19);
  std::vector<IdentificationSample> samples = observe(w, false, 0.1, 7);
  const IdentificationOptions base = noisyReadings(w, 0.1);
  IdentificationOptions none = base, cauchy = base;
  none.loss = RobustLoss::kNone;
  cauchy.loss = RobustLoss::kCauchy;
  IdentificationProblem bad = problemFor(w, samples);  // same start (hand-eye) for every fit
  const IdentificationResult clean = identifyKinematics(bad, none);
  ASSERT_TRUE(clean.converged) << clean.message;
  // Sample 11's detection is garbage: every corner off by ~8 px in random directions.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 8.0);
  for (auto& q : bad.samples[11].observation.q_px) q += Eigen::Vector2d(n(rng), n(rng));
  const IdentificationResult plain = identifyKinematics(bad, none);
  const IdentificationResult robust = identifyKinematics(bad, cauchy);
  ASSERT_TRUE(plain.converged && robust.converged);
  const double plain_dev = maxDeviationInSigma(plain, clean), robust_dev = maxDeviationInSigma(robust, clean);
  std::printf("largest deviation from the clean fit: no loss %.2f sigma, Cauchy %.2f sigma\n", plain_dev, robust_dev);
  EXPECT_GT(plain_dev, 1.0);
  EXPECT_LT(robust_dev, 0.5 * plain_dev);
  EXPECT_GE(robust.outlier_markers, samples[11].observation.markers() - 1);
  EXPECT_LT(robust.outlier_markers, samples[11].observation.markers() + 2);
}

}  // namespace
}  // namespace armcal
