// Joint estimation: Monte-Carlo honesty of the covariance on synthetic corners, the choice among
// IK branches, unreachable poses and missing maps, and the accuracy target on rendered images of a
// simulated study (true model known, readings quantised to the AX-12's 0.29° steps).
#include <gtest/gtest.h>

#include <random>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/core/units.hpp"
#include "armcal/estimation/joint_estimator.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "estimation/estimation_study.hpp"
#include "support/lens_cameras.hpp"

namespace armcal {
namespace {

using armcal::units::kPi;
using armcal::units::kRadPerDeg;

// Exact projections of every map corner at the true configuration, plus Gaussian noise.
std::vector<MarkerDetection> syntheticDetections(const CameraOnArm& s, const Eigen::VectorXd& q, double sigma_px,
                                                 std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  const Pose cam_T_map = camTMapAt(s, q);
  std::vector<MarkerDetection> out;
  for (std::size_t i = 0; i < s.map.markers.size(); ++i) {
    MarkerDetection d;
    d.id = s.map.markers[i].id;
    d.map_index = static_cast<int>(i);
    const auto corners = s.map.cornersInMap(i);
    bool inside = true;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d cam_p = cam_T_map * corners[c];
      d.corners_px[c] = s.camera.project(cam_p) + Eigen::Vector2d(noise(rng), noise(rng));
      inside &= cam_p.z() > 0 && d.corners_px[c].x() > 0 && d.corners_px[c].y() > 0 &&
                d.corners_px[c].x() < s.camera.width - 1 && d.corners_px[c].y() < s.camera.height - 1;
    }
    if (!inside) continue;
    d.pose = estimateSingleMarkerPose(d.corners_px, s.map.markers[i].size, s.camera);
    out.push_back(d);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

TEST(JointEstimator, IdealisationOfACalibratedReactorIsInTheClosedFormClass) {
  const test::Study s = test::makeStudy(1, 3, test::scaledPaperCamera(0.25));
  EXPECT_FALSE(reactorIkInapplicableReason(s.plan.truth).empty()) << "perturbed twists leave the class";
  const RobotModel ideal = reactorIdealisation(s.plan.truth);
  ASSERT_EQ(ideal.dof(), 5);
  EXPECT_TRUE(reactorIkInapplicableReason(ideal).empty());
  EXPECT_DOUBLE_EQ(ideal.joints[1].a, s.plan.truth.joints[1].a);  // lengths kept
}

// Seeded Monte Carlo: the spread of the estimates over noise draws matches the reported σ.
TEST(JointEstimator, ReportedSigmaMatchesMonteCarloSpread) {
  const test::Study s = test::makeStudy(3, 5, paperBaslerCamera());
  std::mt19937_64 rng(11);
  const double sigma_px = 0.1;
  for (const SimulatedSample& sample : s.plan.samples) {
    const int runs = 150;
    Eigen::MatrixXd errors(runs, 5);
    Eigen::VectorXd mean_sigma = Eigen::VectorXd::Zero(5);
    for (int k = 0; k < runs; ++k) {
      const auto det = syntheticDetections(s.truth_setup, sample.q_true, sigma_px, rng);
      ASSERT_GE(det.size(), 3u);
      const JointEstimate e = estimateJoints(det, s.truth_setup, sample.q_read);
      ASSERT_EQ(e.status, EstimateStatus::kOk) << e.message;
      errors.row(k) = (e.q - sample.q_true).transpose();
      mean_sigma += e.sigma / runs;
    }
    for (int j = 0; j < 5; ++j) {
      const double empirical = std::sqrt(errors.col(j).squaredNorm() / runs);
      // 150 draws: the empirical σ is within ±20 % of the true one with > 99 % probability.
      EXPECT_NEAR(empirical / mean_sigma[j], 1.0, 0.2) << "joint " << j + 1 << " empirical " << empirical / kRadPerDeg
                                                       << " deg, reported " << mean_sigma[j] / kRadPerDeg << " deg";
      EXPECT_LT(std::abs(errors.col(j).mean()), 4 * mean_sigma[j] / std::sqrt(runs)) << "unbiased, joint " << j + 1;
    }
  }
}

TEST(JointEstimator, FindsEveryBranchAndChoosesTheOneNearestTheReference) {
  CameraOnArm s;
  s.robot = phantomxReactor();  // nominal: exactly in the closed-form class
  s.camera = paperBaslerCamera();
  s.map = markerMapPreset("paper_a");
  s.ee_T_cam = defaultEeTCam();
  s.base_T_map = defaultBaseTMap();
  const test::Study st = test::makeStudy(4, 9, s.camera);
  std::mt19937_64 rng(2);
  int multi = 0;
  for (const SimulatedSample& sample : st.plan.samples) {
    // Put the nominal arm where the simulation's true arm was: same joints, nominal model.
    const auto det = syntheticDetections(s, sample.q_true, 0.05, rng);
    if (det.size() < 4) continue;  // the nominal arm may see less of the map than the true one
    const JointEstimate first = estimateJoints(det, s, sample.q_true);
    ASSERT_EQ(first.status, EstimateStatus::kOk) << first.message;
    for (int j = 0; j < 5; ++j)
      EXPECT_LT(std::abs(first.q[j] - sample.q_true[j]), 5 * first.sigma[j])
          << "joint " << j + 1 << ", " << det.size() << " markers";
    if (first.solutions.size() < 2) continue;
    ++multi;
    for (std::size_t k = 0; k < first.solutions.size(); ++k) {
      const JointSolution& sol = first.solutions[k];
      if (!sol.converged || sol.rms_px > first.solutions[first.chosen].rms_px + 0.05) continue;
      // Each equivalent branch is chosen when the reference is near it.
      const JointEstimate again = estimateJoints(det, s, sol.q);
      ASSERT_EQ(again.status, EstimateStatus::kOk);
      EXPECT_LT(wrappedJointDistance(s.robot, again.q, sol.q), 1e-6) << sol.branch;
    }
  }
  EXPECT_GT(multi, 0) << "no view had more than one IK branch";
}

// Without any reference the calibrated (perturbed) arm's own configuration is always among the
// solutions, whichever θ1 root the idealised closed form finds closest (regression: only the other
// root's branches were seeded, and frames were wrongly called unreachable).
TEST(JointEstimator, WithoutReferenceTheTrueConfigurationIsAmongTheSolutions) {
  const test::Study s = test::makeStudy(30, 8, paperBaslerCamera());
  std::mt19937_64 rng(6);
  for (std::size_t k = 0; k < s.plan.samples.size(); ++k) {
    const Eigen::VectorXd& q = s.plan.samples[k].q_true;
    const auto det = syntheticDetections(s.truth_setup, q, 0.05, rng);
    if (det.size() < 3) continue;
    const JointEstimate e = estimateJoints(det, s.truth_setup);
    ASSERT_EQ(e.status, EstimateStatus::kOk) << "sample " << k << ": " << e.message;
    double nearest = 1e9;
    for (const JointSolution& sol : e.solutions)
      nearest = std::min(nearest, wrappedJointDistance(s.plan.truth, sol.q, q));
    EXPECT_LT(nearest, std::max(0.5 * kRadPerDeg, 5 * e.sigma.norm()))
        << "sample " << k << " (other branches are tens of degrees away), " << det.size() << " markers, sigma "
        << e.sigma.transpose() / kRadPerDeg << " deg, " << e.solutions.size() << " solutions, chosen rms "
        << e.solutions[e.chosen].rms_px;
  }
}

TEST(JointEstimator, ReportsAMissingMapAndAnUnreachablePose) {
  const test::Study s = test::makeStudy(2, 21, paperBaslerCamera());
  EXPECT_EQ(estimateJoints({}, s.truth_setup).status, EstimateStatus::kMapNotFound);

  // Tilt the camera's approach out of the arm's vertical plane by 4° about the wrist point: a
  // 5-DOF arm cannot take that pose.
  const SimulatedSample& sample = s.plan.samples[0];
  RobotData data(s.plan.truth);
  const Pose base_T_ee = forwardKinematics(s.plan.truth, data, sample.q_true);
  const Eigen::Vector3d z1 = data.base_T_frame[1].linear().col(2);
  const Eigen::Vector3d axis = base_T_ee.linear().col(2).cross(z1).normalized();
  Pose tilted = base_T_ee;
  tilted.linear() = Eigen::AngleAxisd(4 * kRadPerDeg, axis).toRotationMatrix() * base_T_ee.linear();
  CameraOnArm fake = s.truth_setup;
  std::mt19937_64 rng(4);
  // Corners as the camera at the tilted pose sees them.
  const Pose cam_T_map = (tilted * s.truth_setup.ee_T_cam).inverse() * s.truth_setup.base_T_map;
  std::vector<MarkerDetection> det;
  std::normal_distribution<double> noise(0, 0.05);
  for (std::size_t i = 0; i < fake.map.markers.size(); ++i) {
    MarkerDetection d;
    d.id = fake.map.markers[i].id;
    d.map_index = static_cast<int>(i);
    const auto corners = fake.map.cornersInMap(i);
    for (int c = 0; c < 4; ++c)
      d.corners_px[c] = fake.camera.project(cam_T_map * corners[c]) + Eigen::Vector2d(noise(rng), noise(rng));
    d.pose = estimateSingleMarkerPose(d.corners_px, fake.map.markers[i].size, fake.camera);
    det.push_back(d);
  }
  const JointEstimate e = estimateJoints(det, s.truth_setup, sample.q_read);
  EXPECT_EQ(e.status, EstimateStatus::kUnreachable) << e.message;
  EXPECT_EQ(e.chosen, -1);
  EXPECT_EQ(e.q.size(), 0);
  ASSERT_FALSE(e.solutions.empty());
  EXPECT_GT(e.solutions[0].rms_px, 1.0);
  EXPECT_LT(e.map_pose.rms_px, 0.2) << "the free camera pose explains the corners";
  EXPECT_NE(e.message.find("px"), std::string::npos);
}

// The stretched elbow: where the upper arm and the forearm are collinear the shoulder, elbow and
// wrist pitch axes lie in one plane through one line, and the camera pose no longer fixes the three
// pitch joints to first order. Such an image is reported `singular` with the joints named, never
// `ok` with σ = inf (issue 11).
TEST(JointEstimator, AStretchedElbowIsReportedSingularWithTheJointsNamed) {
  CameraOnArm s;
  s.robot = phantomxReactor();
  s.camera = paperBaslerCamera();
  s.map = markerMapPreset("paper_a");
  s.ee_T_cam = defaultEeTCam();
  s.base_T_map = defaultBaseTMap();
  // q3 of the stretched elbow: the smallest singular value of the 6×5 Jacobian over q3.
  RobotData data(s.robot);
  auto smallest = [&](double q3) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
    q[2] = q3;
    const Eigen::MatrixXd J = geometricJacobian(s.robot, data, q);
    return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
  };
  double q3 = 0, best = 1e9;
  for (double t = -170 * kRadPerDeg; t < 170 * kRadPerDeg; t += 0.5 * kRadPerDeg)
    if (const double v = smallest(t); v < best) best = v, q3 = t;
  for (double h = 0.25 * kRadPerDeg; h > 1e-12; h /= 2)  // refine by halving steps
    for (double t : {q3 - h, q3 + h})
      if (const double v = smallest(t); v < best) best = v, q3 = t;
  ASSERT_LT(best, 1e-9) << "no stretched-elbow singularity found";
  // A stretched configuration from which the camera sees the map.
  std::mt19937_64 rng(3);
  std::vector<MarkerDetection> det;
  Eigen::VectorXd q(5);
  for (double q2 = -150; q2 <= 150 && det.size() < 6; q2 += 5) {
    for (double q4 = -150; q4 <= 150 && det.size() < 6; q4 += 5) {
      for (double q1 = -180; q1 < 180 && det.size() < 6; q1 += 15) {
        q << q1 * kRadPerDeg, q2 * kRadPerDeg, q3, q4 * kRadPerDeg, 0;
        if (camTMapAt(s, q).translation().z() < 0.1) continue;
        det = syntheticDetections(s, q, 0.0, rng);
      }
    }
  }
  ASSERT_GE(det.size(), 6u) << "no stretched configuration sees the map";
  const JointEstimate e = estimateJoints(det, s, q);
  EXPECT_EQ(e.status, EstimateStatus::kSingular) << e.message << " at q = " << q.transpose() / kRadPerDeg << " deg";
  EXPECT_EQ(toString(e.status), "singular");
  std::cout << "  " << e.message << "\n";
  EXPECT_NE(e.message.find("q2, q3 and q4"), std::string::npos) << e.message << " (the three pitch joints)";
  EXPECT_NE(e.message.find("singular configuration"), std::string::npos) << e.message;
  ASSERT_EQ(e.q.size(), 5);
  EXPECT_LT((camTMapAt(s, e.q).inverse() * camTMapAt(s, q)).translation().norm(), 1e-6)
      << "the configuration given fits the image";
  // 20° away from the singularity the same arm is estimated normally.
  q[2] = q3 + 20 * kRadPerDeg;
  const auto det_away = syntheticDetections(s, q, 0.05, rng);
  if (det_away.size() >= 4) {
    const JointEstimate away = estimateJoints(det_away, s, q);
    EXPECT_EQ(away.status, EstimateStatus::kOk) << away.message;
  }
}

/// Joint errors against the truth: RMS of the estimates and of the readings, share inside 3σ.
struct JointErrorTally {
  double se = 0, sr = 0;
  int n = 0, inside = 0;
  /// Adds one joint: estimate error, reading error, reported σ [rad]; true when inside 3σ.
  bool add(double err, double reading_err, double sigma) {
    se += err * err;
    sr += reading_err * reading_err;
    ++n;
    const bool in = std::abs(err) <= 3 * sigma;
    inside += in;
    return in;
  }
  double rmsDeg() const { return std::sqrt(se / n) / kRadPerDeg; }
  double readingRmsDeg() const { return std::sqrt(sr / n) / kRadPerDeg; }
};

// The accuracy target of issue 6 on rendered images (blur 0.8 px, noise σ 2 grey levels) with the
// TRUE model: joints within 0.05° RMS of the truth, ≥ 1.5× finer than the 0.29° readings, and the
// truth within 3σ for ≥ 99 % of the joints.
TEST(JointEstimator, AccuracyTargetOnRenderedStudy) {
  const test::Study s = test::makeStudy(20, 1, paperBaslerCamera());
  JointErrorTally tally;
  for (std::size_t k = 0; k < s.plan.samples.size(); ++k) {
    const SimulatedSample& sample = s.plan.samples[k];
    const cv::Mat img = test::renderAt(s, sample.q_true, 100 + k);
    const MarkerDetections det = detectMapMarkers(img, s.truth_setup.map, s.truth_setup.camera);
    const JointEstimate e = estimateJoints(det.markers, s.truth_setup, sample.q_read);
    ASSERT_EQ(e.status, EstimateStatus::kOk) << "sample " << k << ": " << e.message;
    for (int j = 0; j < 5; ++j) {
      const double err = e.q[j] - sample.q_true[j];
      if (!tally.add(err, sample.q_read[j] - sample.q_true[j], e.sigma[j])) {
        std::printf("outside 3 sigma: sample %zu joint %d: error %.4f deg, sigma %.4f deg\n", k, j + 1,
                    err / kRadPerDeg, e.sigma[j] / kRadPerDeg);
      }
    }
  }
  const double rms_est = tally.rmsDeg(), rms_read = tally.readingRmsDeg();
  const int n = tally.n, inside = tally.inside;
  RecordProperty("rms_estimate_deg", std::to_string(rms_est));
  RecordProperty("rms_reading_deg", std::to_string(rms_read));
  std::printf("estimate RMS %.4f deg, reading RMS %.4f deg, within 3 sigma %d/%d\n", rms_est, rms_read, inside, n);
  EXPECT_LT(rms_est, 0.05);
  EXPECT_LT(rms_est * 1.5, 0.085) << "at least 1.5x finer than the servo's own reading error";
  EXPECT_GE(inside, static_cast<int>(std::ceil(0.99 * n)));
}

// Through a 120° fisheye (equidistant) lens, rendered by the renderer's fisheye projection: every
// image gives an `ok` estimate and the truth lies inside 3σ. Treating the lens as a Brown–Conrady
// lens with the same coefficients (what armcal did before lens models) fails the same images.
TEST(JointEstimator, RenderedStudyThroughAFisheyeLens) {
  const test::Study s = test::makeStudy(12, 5, test::fisheyeCamera());
  CameraOnArm brown = s.truth_setup;
  brown.camera.lens = LensModel::kBrown;
  JointErrorTally tally;
  std::vector<double> brown_best_px;  // per image: the best fit's RMS when the lens is taken as brown
  for (std::size_t k = 0; k < s.plan.samples.size(); ++k) {
    const SimulatedSample& sample = s.plan.samples[k];
    const cv::Mat img = test::renderAt(s, sample.q_true, 300 + k);
    const MarkerDetections det = detectMapMarkers(img, s.truth_setup.map, s.truth_setup.camera);
    const JointEstimate e = estimateJoints(det.markers, s.truth_setup, sample.q_read);
    ASSERT_EQ(e.status, EstimateStatus::kOk) << "sample " << k << ": " << e.message;
    EXPECT_LT(e.solutions[e.chosen].rms_px, 0.5) << "sample " << k;
    for (int j = 0; j < 5; ++j) tally.add(e.q[j] - sample.q_true[j], sample.q_read[j] - sample.q_true[j], e.sigma[j]);
    const JointEstimate b = estimateJoints(det.markers, brown, sample.q_read);
    double best = 1e3;  // no solution at all: a failure as well
    for (const JointSolution& sol : b.solutions) best = std::min(best, sol.rms_px);
    brown_best_px.push_back(best);
  }
  std::sort(brown_best_px.begin(), brown_best_px.end());
  const double brown_median_px = brown_best_px[brown_best_px.size() / 2];
  std::printf("fisheye: estimate RMS %.4f deg, reading RMS %.4f deg, within 3 sigma %d/%d; as brown: median %.2f px\n",
              tally.rmsDeg(), tally.readingRmsDeg(), tally.inside, tally.n, brown_median_px);
  EXPECT_GE(tally.inside, static_cast<int>(std::ceil(0.99 * tally.n)));
  EXPECT_GT(brown_median_px, 10.0) << "the lens model matters on these images";
}

}  // namespace
}  // namespace armcal

namespace armcal {
namespace {

// Issue 6's accuracy target with the CALIBRATED model: the arm identified from 40 rendered images
// (calibration samples planned by O1, 0.29° readings, the project's detector, pixel σ estimated
// from the residuals), then the 20 held-out configurations estimated from rendered images: joints
// within 0.05° RMS of the truth, ≥ 1.5× finer than the readings, and the σ — which include the
// identification's parameter covariance propagated to first order — honest (truth inside 3σ for
// ≥ 99 % of the joints); without the model's share they are not.
TEST(JointEstimator, AccuracyTargetWithTheCalibratedModel) {
  const test::Study view = test::makeStudy(40, 2, paperBaslerCamera(), 400, 20);  // the TRUE arm takes the pictures
  const SimulationOptions& o = view.options;
  const SimulationPlan& plan = view.plan;
  IdentificationProblem p;
  p.nominal = o.nominal;
  p.camera = o.camera;
  std::vector<Pose> base_T_ee, cam_T_map;
  for (const SimulatedSample& s : plan.samples) {
    if (s.held_out) continue;
    IdentificationSample is;
    is.name = "s" + std::to_string(p.samples.size());
    is.q = s.q_read;
    is.observation = observeMap(test::renderAt(view, s.q_true, 900 + p.samples.size()), o.map, o.camera);
    ASSERT_GE(is.observation.markers(), 3u);
    base_T_ee.push_back(forwardKinematics(o.nominal, is.q));
    cam_T_map.push_back(estimateCamTMap(is.observation, o.camera));
    p.samples.push_back(is);
  }
  const HandEyeResult he = solveHandEye(base_T_ee, cam_T_map);
  p.ee_T_cam = he.best().ee_T_cam;
  p.base_T_map = he.best().base_T_map;
  IdentificationOptions io;  // pixel σ: estimated from the residuals
  io.joint_sigma = o.joint_quantum / std::sqrt(12.0);
  const IdentificationResult r = identifyKinematics(p, io);
  ASSERT_TRUE(r.converged) << r.message;

  CameraOnArm calibrated;
  calibrated.robot = r.model;
  calibrated.camera = o.camera;
  calibrated.map = o.map;
  calibrated.ee_T_cam = r.ee_T_cam;
  calibrated.base_T_map = r.base_T_map;
  CameraOnArm without = calibrated;
  calibrated.model_covariance = {r.covariance_names, r.covariance};

  JointErrorTally tally, tally_without;
  Eigen::VectorXd per = Eigen::VectorXd::Zero(5), per_true = per, msig = per, msig_model = per;
  for (std::size_t k = 0; k < plan.samples.size(); ++k) {
    const SimulatedSample& sample = plan.samples[k];
    if (!sample.held_out) continue;
    const cv::Mat img = test::renderAt(view, sample.q_true, 500 + k);
    const MarkerDetections det = detectMapMarkers(img, o.map, o.camera);
    const JointEstimate e = estimateJoints(det.markers, calibrated, sample.q_read);
    ASSERT_EQ(e.status, EstimateStatus::kOk) << "sample " << k << ": " << e.message;
    const JointEstimate e0 = estimateJoints(det.markers, without, sample.q_read);
    const JointEstimate et = estimateJoints(det.markers, view.truth_setup, sample.q_read);
    ASSERT_EQ(e0.status, EstimateStatus::kOk);
    EXPECT_LT((e.q - e0.q).norm(), 1e-9) << "the covariance does not move the estimate";
    EXPECT_GT(e.model_covariance.trace(), 0);
    EXPECT_NEAR((e.covariance - e.model_covariance - e0.covariance).norm(), 0, 1e-6 * e0.covariance.norm());
    for (int j = 0; j < 5; ++j) {
      const double err = e.q[j] - sample.q_true[j], rerr = sample.q_read[j] - sample.q_true[j];
      tally.add(err, rerr, e.sigma[j]);
      tally_without.add(err, rerr, e0.sigma[j]);
      per[j] += err * err;
      per_true[j] += std::pow(et.q[j] - sample.q_true[j], 2);
      msig[j] += e.covariance(j, j);
      msig_model[j] += e.model_covariance(j, j);
      if (std::abs(err) > 3 * e.sigma[j]) {
        std::printf("outside 3 sigma: sample %zu joint %d: error %.4f deg, sigma %.4f deg\n", k, j + 1,
                    err / kRadPerDeg, e.sigma[j] / kRadPerDeg);
      }
    }
  }
  const double rms_est = tally.rmsDeg(), rms_read = tally.readingRmsDeg();
  const int n = tally.n, inside = tally.inside, inside_without = tally_without.inside;
  std::printf(
      "calibrated model: estimate RMS %.4f deg, reading RMS %.4f deg, within 3 sigma %d/%d "
      "(%d/%d with the pixel noise alone)\n",
      rms_est, rms_read, inside, n, inside_without, n);
  RecordProperty("rms_estimate_calibrated_deg", std::to_string(rms_est));
  RecordProperty("within_3sigma_calibrated", std::to_string(inside) + "/" + std::to_string(n));
  auto show = [&](const Eigen::VectorXd& v) {
    std::string t;
    for (int j = 0; j < 5; ++j) t += std::to_string(std::sqrt(v[j] / (n / 5)) / kRadPerDeg) + " ";
    return t;
  };
  std::printf(
      "per joint RMS [deg], calibrated model: %s\n  true model on the same images: %s\n"
      "  reported sigma (RMS): %s\n  of it the model's share: %s\n",
      show(per).c_str(), show(per_true).c_str(), show(msig).c_str(), show(msig_model).c_str());
  EXPECT_LT(rms_est, 0.05);
  EXPECT_LT(rms_est * 1.5, 0.085) << "at least 1.5x finer than the servo's own reading error";
  EXPECT_GE(inside, static_cast<int>(std::ceil(0.99 * n))) << "sigma with the model's share are honest";
  EXPECT_LT(inside_without, static_cast<int>(std::ceil(0.99 * n))) << "the pixel noise alone understates sigma";
  EXPECT_LT(std::sqrt(per_true.sum() / n) / kRadPerDeg, 0.05) << "the true model meets the target on the same images";
}

}  // namespace
}  // namespace armcal
