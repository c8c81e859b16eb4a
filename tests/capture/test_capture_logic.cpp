// The capture's pure decisions: settle detection, sharpness and best-of-N, the exposure and
// map-in-view checks, joint-range coverage, the chessboard coverage grid and its stop rule.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "armcal/calibration/simulation.hpp"
#include "armcal/capture/image_coverage.hpp"
#include "armcal/capture/joint_coverage.hpp"
#include "armcal/capture/sample_checks.hpp"
#include "armcal/capture/settle_detector.hpp"
#include "armcal/capture/sharpness.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "estimation/estimation_study.hpp"

namespace armcal {
namespace {

using armcal::units::kRadPerDeg;

Eigen::VectorXd joints(double a, double b) {
  Eigen::VectorXd q(2);
  q << a, b;
  return q;
}

TEST(SettleDetector, SettlesAfterTheStableTimeWithoutMovingFlag) {
  SettleDetector s({0.2 * kRadPerDeg, 0.5, 10.0});
  s.start(0.0);
  // Moving flag set: never settles while it is.
  EXPECT_EQ(s.update(joints(0, 0), 0.0, true), SettleState::kMoving);
  EXPECT_EQ(s.update(joints(0, 0), 0.6, true), SettleState::kMoving);
  // Flag clear, readings within tolerance: settling until 0.5 s have passed.
  EXPECT_EQ(s.update(joints(0, 0), 0.7, false), SettleState::kSettling);  // the window starts here
  EXPECT_EQ(s.update(joints(0.1 * kRadPerDeg, 0), 0.9, false), SettleState::kSettling);
  EXPECT_EQ(s.update(joints(0.05 * kRadPerDeg, 0.1 * kRadPerDeg), 1.1, false), SettleState::kSettling);
  EXPECT_NEAR(s.stillFor(), 0.4, 1e-12);
  EXPECT_EQ(s.update(joints(0.0, 0.1 * kRadPerDeg), 1.2, false), SettleState::kSettled);
  EXPECT_NE(s.describe().find("settled"), std::string::npos) << s.describe();
}

TEST(SettleDetector, ADriftBeyondTheToleranceRestartsTheWindow) {
  SettleDetector s({0.2 * kRadPerDeg, 0.5, 10.0});
  s.start(0.0);
  s.update(joints(0, 0), 0.0, false);
  // A slow drift: each step is small, but the spread over the window exceeds the tolerance.
  EXPECT_EQ(s.update(joints(0, 0.15 * kRadPerDeg), 0.2, false), SettleState::kSettling);
  EXPECT_EQ(s.update(joints(0, 0.3 * kRadPerDeg), 0.4, false), SettleState::kMoving);
  EXPECT_NE(s.describe().find("joint 2"), std::string::npos) << s.describe();
  EXPECT_EQ(s.update(joints(0, 0.3 * kRadPerDeg), 0.8, false), SettleState::kSettling);
  EXPECT_EQ(s.update(joints(0, 0.3 * kRadPerDeg), 0.9, false), SettleState::kSettled);
}

TEST(SettleDetector, TimesOutAndSaysWhy) {
  SettleDetector s({0.1 * kRadPerDeg, 0.5, 2.0});
  s.start(10.0);
  SettleState st = SettleState::kMoving;
  for (int k = 0; k <= 30; ++k) st = s.update(joints(0.3 * kRadPerDeg * (k % 2), 0), 10.0 + 0.1 * k, false);
  EXPECT_EQ(st, SettleState::kTimedOut);
  EXPECT_NE(s.describe().find("not settled after 3.0 s"), std::string::npos) << s.describe();
  EXPECT_NE(s.describe().find("joint 1"), std::string::npos) << s.describe();
  // A fresh start forgets the old readings.
  s.start(20.0);
  s.update(joints(0, 0), 20.0, false);
  EXPECT_EQ(s.update(joints(0, 0), 20.6, false), SettleState::kSettled);
  EXPECT_THROW(SettleDetector({-1.0, 0.5, 1.0}), InputError);
}

/// A rendered view of map paper_a through a small camera, optionally blurred more.
struct MapView {
  CameraModel camera;
  MarkerMap map = markerMapPreset("paper_a");
  Pose cam_T_map = Pose::Identity();
  cv::Mat render(double blur, double noise, std::uint64_t seed) const {
    RenderOptions r;
    r.blur_sigma_px = blur;
    r.noise_sigma = noise;
    r.noise_seed = seed;
    return renderPlanarTarget(camera, MarkerMapTexture(map), cam_T_map, r);
  }
};

MapView mapView(double distance, double shift_x = 0) {
  MapView v;
  v.camera = test::scaledPaperCamera(0.4);
  v.cam_T_map.linear() = fromRollPitchYaw(M_PI, 0.03, 0.02);
  v.cam_T_map.translation() = Eigen::Vector3d(shift_x, 0.01, distance);
  return v;
}

TEST(Sharpness, TheLeastBlurredFrameOfAViewIsChosen) {
  const MapView v = mapView(1.0);
  std::vector<cv::Mat> frames = {v.render(2.0, 2, 1), v.render(0.8, 2, 2), v.render(1.4, 2, 3), v.render(3.0, 2, 4)};
  std::vector<double> scores;
  EXPECT_EQ(sharpestFrame(frames, &scores), 1u);
  ASSERT_EQ(scores.size(), 4u);
  EXPECT_GT(scores[2], scores[0]);
  EXPECT_GT(scores[0], scores[3]);
  // Colour input gives the grey image's score.
  cv::Mat bgr;
  cv::cvtColor(frames[1], bgr, cv::COLOR_GRAY2BGR);
  EXPECT_NEAR(imageSharpness(bgr), scores[1], 1e-6 * scores[1]);
  EXPECT_THROW(sharpestFrame({}), InputError);
  EXPECT_THROW(imageSharpness(cv::Mat()), InputError);
}

TEST(SampleChecks, JointsMovedDuringTheExposureAreRejected) {
  EXPECT_TRUE(jointsUnchanged(joints(0.1, 0.2), joints(0.1, 0.2 + 0.05 * kRadPerDeg), 0.1 * kRadPerDeg).ok);
  const CheckVerdict v = jointsUnchanged(joints(0.1, 0.2), joints(0.1, 0.2 + 0.3 * kRadPerDeg), 0.1 * kRadPerDeg);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.reason.find("joint 2 moved 0.300 deg"), std::string::npos) << v.reason;
  EXPECT_FALSE(jointsUnchanged(joints(0, 0), Eigen::VectorXd::Zero(3), 1).ok);
}

TEST(SampleChecks, MarkersNearTheBorderDoNotCountAsInView) {
  // Centred: all six markers of paper_a well inside.
  const MapView centred = mapView(1.5);
  const MarkerDetections all = detectMapMarkers(centred.render(0.8, 2, 5), centred.map, centred.camera);
  ASSERT_EQ(all.markers.size(), 6u);
  MapViewCheck c = checkMapView(all, centred.camera, {6, 20});
  EXPECT_TRUE(c.ok) << c.reason;
  EXPECT_EQ(c.in_view, 6);
  // Shifted so one column of markers is cut or touches the border: detected ones near it don't count.
  const MapView shifted = mapView(1.5, 0.2);
  const MarkerDetections some = detectMapMarkers(shifted.render(0.8, 2, 6), shifted.map, shifted.camera);
  c = checkMapView(some, shifted.camera, {6, 20});
  EXPECT_FALSE(c.ok);
  EXPECT_LT(c.in_view, 6);
  EXPECT_NE(c.reason.find("need 6"), std::string::npos) << c.reason;
  // The margin is what decides: with a margin larger than the image, nothing is in view.
  c = checkMapView(all, centred.camera, {1, 1000});
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.in_view, 0);
  EXPECT_EQ(c.detected, 6);
  EXPECT_NE(c.reason.find("6 more near the border"), std::string::npos) << c.reason;
}

TEST(JointCoverage, BinsPerJointAndSummary) {
  JointCoverage cov(joints(-1, 0), joints(1, 2), 4);
  EXPECT_DOUBLE_EQ(cov.minFraction(), 0);
  cov.add(joints(-0.9, 0.1));
  cov.add(joints(0.9, 0.2));
  cov.add(joints(5.0, 1.9));  // outside: the end bin
  EXPECT_DOUBLE_EQ(cov.fraction(0), 0.5);
  EXPECT_DOUBLE_EQ(cov.fraction(1), 0.5);
  cov.add(joints(-0.1, 0.9));
  EXPECT_DOUBLE_EQ(cov.fraction(0), 0.75);
  EXPECT_EQ(cov.summary(), "q1 75% q2 75%");
  EXPECT_EQ(cov.count(), 4u);
  EXPECT_THROW(cov.add(Eigen::VectorXd::Zero(3)), InputError);
  EXPECT_THROW(JointCoverage(joints(0, 1), joints(0, 2)), InputError);
}

TEST(ImageCoverage, CellsRegionsAndStopRule) {
  ImageCoverage cov(cv::Size(800, 600), 4, 3);
  EXPECT_EQ(cov.cells(), 12);
  const std::vector<cv::Point2f> centre = {{350, 250}, {450, 250}, {350, 350}, {450, 350}, {-5, 10}};
  EXPECT_EQ(cov.newCells(centre), 2);  // columns 1 and 2 of the middle row; the outside point ignored
  EXPECT_EQ(cov.add(centre), 2);
  EXPECT_EQ(cov.newCells(centre), 0);
  EXPECT_EQ(cov.toText(), "....\n.##.\n....\n");
  EXPECT_NE(cov.uncoveredRegions().find("top-left"), std::string::npos);
  const CoverageStopRule rule{0.75, 3};
  std::vector<cv::Point2f> rest;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (r != 2) rest.push_back(cv::Point2f(c * 200 + 100.f, r * 200 + 100.f));
  cov.add(rest);
  EXPECT_EQ(cov.covered(), 8);
  EXPECT_FALSE(rule.done(cov, 5)) << "8 of 12 cells < 75 %";
  cov.add({{100, 500}});
  EXPECT_TRUE(cov.fraction() >= 0.75);
  EXPECT_FALSE(rule.done(cov, 2)) << "too few views";
  EXPECT_TRUE(rule.done(cov, 3));
  EXPECT_EQ(cov.uncoveredRegions(), "bottom-centre, bottom-right");
  EXPECT_THROW((CoverageStopRule{1.5, 3}.validate()), InputError);
  EXPECT_THROW(ImageCoverage(cv::Size(0, 10)), InputError);
}

}  // namespace
}  // namespace armcal
