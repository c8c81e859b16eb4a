// Single-marker IPPE poses, the robust map pose and its covariance against closed-form truth
// (exactly projected corners, seeded noise), also through a fisheye lens, and the hinted detection
// path on a rendered frame.
#include <gtest/gtest.h>

#include <iostream>
#include <opencv2/imgproc.hpp>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"
#include "support/lens_cameras.hpp"

namespace armcal {
namespace {

Pose randomView(std::mt19937_64& rng, double distance) {
  std::uniform_real_distribution<double> u(-1, 1);
  Pose T = Pose::Identity();
  T.linear() = fromRollPitchYaw(M_PI + 0.4 * u(rng), 0.4 * u(rng), M_PI * u(rng));
  T.translation() = Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), distance);
  return T;
}

// Detections of every marker of `map` at their exact projections (plus optional noise).
std::vector<MarkerDetection> exactDetections(const MarkerMap& map, const CameraModel& cam, const Pose& cam_T_map,
                                             double noise_px, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, noise_px);
  std::vector<MarkerDetection> out;
  for (std::size_t i = 0; i < map.markers.size(); ++i) {
    MarkerDetection d;
    d.id = map.markers[i].id;
    d.map_index = static_cast<int>(i);
    const auto c = map.cornersInMap(i);
    for (int k = 0; k < 4; ++k) d.corners_px[k] = cam.project(cam_T_map * c[k]) + Eigen::Vector2d(n(rng), n(rng));
    d.pose = estimateSingleMarkerPose(d.corners_px, map.markers[i].size, cam);
    out.push_back(d);
  }
  return out;
}

TEST(MarkerPose, IppeRecoversExactPosesThroughDistortion) {
  const CameraModel cam = paperBaslerCamera();
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose truth = randomView(rng, 0.6 + 0.01 * trial);
    MarkerCorners q;
    const auto obj = markerCornersInMarker(0.08);
    for (int k = 0; k < 4; ++k) q[k] = cam.project(truth * obj[k]);
    const SingleMarkerPose p = estimateSingleMarkerPose(q, 0.08, cam);
    EXPECT_LT((p.cam_T_marker[0].translation() - truth.translation()).norm(), 1e-6) << trial;
    EXPECT_LT(rotationAngleBetween(p.cam_T_marker[0].rotation(), truth.rotation()), 1e-6) << trial;
    EXPECT_LT(p.reprojection_rms_px[0], 1e-5);
    EXPECT_GE(p.reprojection_rms_px[1], p.reprojection_rms_px[0]);
  }
  EXPECT_THROW(estimateSingleMarkerPose({}, 0.0, cam), InputError);
}

TEST(MarkerPose, AmbiguityFlagFollowsTheSecondCandidate) {
  const CameraModel cam = paperBaslerCamera();
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0, 0.2);
  const auto obj = markerCornersInMarker(0.02);
  // A small marker far away and nearly face-on: both candidates explain noisy corners.
  Pose far = Pose::Identity();
  far.linear() = fromRollPitchYaw(M_PI + 0.02, 0.01, 0.3);
  far.translation() = Eigen::Vector3d(0, 0, 3.0);
  MarkerCorners q;
  for (int k = 0; k < 4; ++k) q[k] = cam.project(far * obj[k]) + Eigen::Vector2d(n(rng), n(rng));
  EXPECT_TRUE(estimateSingleMarkerPose(q, 0.02, cam).ambiguous);
  // A large, strongly tilted, close marker: the mirror pose is clearly worse.
  Pose tilted = Pose::Identity();
  tilted.linear() = fromRollPitchYaw(M_PI + 0.6, 0.3, 0.2);
  tilted.translation() = Eigen::Vector3d(0, 0, 0.4);
  const auto big = markerCornersInMarker(0.08);
  for (int k = 0; k < 4; ++k) q[k] = cam.project(tilted * big[k]);
  const SingleMarkerPose p = estimateSingleMarkerPose(q, 0.08, cam);
  EXPECT_FALSE(p.ambiguous) << p.reprojection_rms_px[0] << " " << p.reprojection_rms_px[1];
}

TEST(MapPose, ExactCornersGiveTheTruthAndEq14) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_a");
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose truth = randomView(rng, 1.1);
    const MapPose mp = estimateMapPose(exactDetections(map, cam, truth, 0, rng), map, cam);
    EXPECT_LT((mp.cam_T_map.translation() - truth.translation()).norm(), 1e-7);
    EXPECT_LT(rotationAngleBetween(mp.cam_T_map.rotation(), truth.rotation()), 1e-8);
    // Paper eq. 14: P_c = -R^T t, R_c = R^T.
    const Eigen::Vector3d pc = -truth.rotation().transpose() * truth.translation();
    EXPECT_LT((mp.map_p_cam - pc).norm(), 1e-7);
    EXPECT_LT(
        (fromRollPitchYaw(mp.map_rpy_cam.x(), mp.map_rpy_cam.y(), mp.map_rpy_cam.z()) - truth.rotation().transpose())
            .norm(),
        1e-7);
    EXPECT_EQ(mp.used_ids.size(), 6u);
    EXPECT_EQ(mp.residuals.size(), 24u);
    EXPECT_LT(mp.max_px, 1e-4);
  }
}

TEST(MapPose, RejectsOneMisdetectedMarkerAndSurvivesMissingOnes) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_c");
  std::mt19937_64 rng(6);
  const Pose truth = randomView(rng, 1.1);
  auto dets = exactDetections(map, cam, truth, 0.05, rng);
  // Marker 5's corners shifted by 12 px (e.g. a neighbour's edge taken for its own).
  for (auto& q : dets[4].corners_px) q += Eigen::Vector2d(12, -5);
  dets[4].pose = estimateSingleMarkerPose(dets[4].corners_px, map.markers[4].size, cam);
  dets.erase(dets.begin() + 7);  // and two markers not seen
  dets.erase(dets.begin());
  const MapPose mp = estimateMapPose(dets, map, cam);
  ASSERT_EQ(mp.rejected.size(), 1u);
  EXPECT_EQ(mp.rejected[0].id, 5);
  EXPECT_NE(mp.rejected[0].reason.find("marker 5"), std::string::npos);
  EXPECT_EQ(mp.used_ids, (std::vector<int>{2, 3, 4, 6, 7, 9}));
  EXPECT_LT((mp.map_p_cam - truth.inverse().translation()).norm(), 1e-3);
  EXPECT_THROW(estimateMapPose({}, map, cam), NotFoundError);
}

// Corners seen through a fisheye lens but posed with a pinhole camera that is not that lens: no
// marker fits any candidate pose, and that is an error, not a map pose resting on no marker (it
// made the joint estimator run Ceres on zero residuals).
TEST(MapPose, NoConsistentMarkerIsNotFoundNotAnEmptyPose) {
  CameraModel fish = paperBaslerCamera();
  fish.lens = LensModel::kFisheye;
  fish.fx = fish.fy = 900;
  fish.dist = {0.02, -0.01, 0.003, -0.0005};
  CameraModel wrong = fish;
  wrong.lens = LensModel::kBrown;
  wrong.dist = {1.5, 0, 0, 0, 0};
  const MarkerMap map = markerMapPreset("paper_a");
  std::mt19937_64 rng(8);
  const Pose truth = randomView(rng, 0.3);
  auto dets = exactDetections(map, fish, truth, 0, rng);
  ASSERT_FALSE(dets.empty());
  EXPECT_NO_THROW(estimateMapPose(dets, map, fish));
  try {
    const MapPose mp = estimateMapPose(dets, map, wrong);
    ADD_FAILURE() << "a map pose resting on " << mp.used_ids.size() << " markers";
  } catch (const NotFoundError& e) {
    EXPECT_NE(std::string(e.what()).find("consistent with one map pose"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lens model"), std::string::npos) << e.what();
  }
}

TEST(MapPose, CovarianceMatchesMonteCarlo) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_a");
  std::mt19937_64 rng(7);
  const Pose truth = randomView(rng, 1.1);
  const double sigma = 0.3;
  const int trials = 300;
  std::vector<Eigen::Vector3d> positions;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  for (int t = 0; t < trials; ++t) {
    const MapPose mp = estimateMapPose(exactDetections(map, cam, truth, sigma, rng), map, cam);
    positions.push_back(mp.map_p_cam);
    predicted += mp.map_p_cam_covariance / trials;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : positions) mean += p / trials;
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  for (const auto& p : positions) sample += (p - mean) * (p - mean).transpose() / (trials - 1);
  for (int i = 0; i < 3; ++i) {
    const double ratio = std::sqrt(sample(i, i) / predicted(i, i));
    EXPECT_GT(ratio, 0.8) << "axis " << i;
    EXPECT_LT(ratio, 1.25) << "axis " << i;
  }
}

// Marker and map poses through a 120° fisheye lens: exact corners give the exact pose (the model
// is carried through IPPE, the Ceres refinement and the covariance), and rendered frames at 1 m —
// on the axis and ~40° off it — give the map pose within 0.1 mm of the truth.
TEST(LensMapPose, FisheyeExactCornersGiveTheExactPose) {
  const CameraModel cam = test::fisheyeCamera();
  const MarkerMap map = markerMapPreset("paper_a");
  std::mt19937_64 rng(8);
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(640, 480), Eigen::Vector2d(1100, 300), Eigen::Vector2d(150, 800)}) {
    const Pose truth = targetPoseAt(cam, Eigen::Vector3d::Zero(), q, 1.0, fromRollPitchYaw(M_PI + 0.2, -0.15, 0.4));
    const MapPose mp = estimateMapPose(exactDetections(map, cam, truth, 0, rng), map, cam);
    EXPECT_LT((mp.cam_T_map.translation() - truth.translation()).norm(), 1e-7) << q.transpose();
    EXPECT_LT(rotationAngleBetween(mp.cam_T_map.rotation(), truth.rotation()), 1e-8);
    EXPECT_LT(mp.max_px, 1e-4);
  }
}

TEST(LensMapPose, FisheyeRenderedMapPoseWithinATenthOfAMillimetreAtOneMetre) {
  const CameraModel cam = test::fisheyeCamera();
  const MarkerMap map = markerMapPreset("paper_a");
  const MarkerMapTexture texture(map, MarkerMapTexture::sheetBounds(0.297, 0.42));
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2;
  // The map's centre on the axis, then about 40° off it (r ≈ 0.7 rad · f in the image).
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(640, 480), Eigen::Vector2d(1060, 480), Eigen::Vector2d(420, 250)}) {
    Pose truth = targetPoseAt(cam, Eigen::Vector3d::Zero(), q, 1.0, fromRollPitchYaw(M_PI + 0.25, 0.1, 0.3));
    truth.translation() *= 1.0 / truth.translation().norm();  // 1 m from the camera
    const cv::Mat img = renderPlanarTarget(cam, texture, truth, ro);
    const MarkerDetections det = detectMapMarkers(img, map, cam);
    ASSERT_EQ(det.markers.size(), map.markers.size()) << q.transpose();
    const MapPose mp = estimateMapPose(det.markers, map, cam);
    const double err_mm = 1e3 * (mp.cam_T_map.translation() - truth.translation()).norm();
    std::cout << "fisheye map pose at 1 m, centre at (" << q.x() << ", " << q.y() << ") px: error " << err_mm << " mm, "
              << rotationAngleBetween(mp.cam_T_map.rotation(), truth.rotation()) * 180 / M_PI << " deg, rms "
              << mp.rms_px << " px\n";
    EXPECT_LT(err_mm, 0.1) << q.transpose();
  }
}

TEST(MarkerDetector, HintsGiveTheSameCornersAndFallBackWhenWrong) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_c");
  const Pose truth =
      targetPoseAt(cam, Eigen::Vector3d::Zero(), {1200, 1000}, 1.1, fromRollPitchYaw(M_PI + 0.1, 0.05, 0.1));
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2;
  const cv::Mat img =
      renderPlanarTarget(cam, MarkerMapTexture(map, MarkerMapTexture::sheetBounds(0.21, 0.297)), truth, ro);
  const MarkerDetections plain = detectMapMarkers(img, map, cam);
  ASSERT_EQ(plain.markers.size(), 9u);
  EXPECT_FALSE(plain.used_hints);
  // Hints from a pose 1.5 mm / 0.1° off (the previous frame).
  Pose prev = truth;
  prev.pretranslate(Eigen::Vector3d(0.0015, -0.001, 0.001));
  prev.prerotate(Eigen::AngleAxisd(0.0017, Eigen::Vector3d::UnitZ()));
  const MarkerDetections hinted = detectMapMarkers(img, map, cam, {}, predictMarkerHints(map, cam, prev));
  EXPECT_TRUE(hinted.used_hints);
  ASSERT_EQ(hinted.markers.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i)
    for (int k = 0; k < 4; ++k)
      EXPECT_LT((hinted.markers[i].corners_px[k] - plain.markers[i].corners_px[k]).norm(), 0.02);
  // Hints for the wrong place (5 cm off): the full search runs and finds every marker.
  Pose wrong = truth;
  wrong.pretranslate(Eigen::Vector3d(0.05, 0.03, 0));
  const MarkerDetections fallback = detectMapMarkers(img, map, cam, {}, predictMarkerHints(map, cam, wrong));
  EXPECT_FALSE(fallback.used_hints);
  EXPECT_EQ(fallback.markers.size(), 9u);
  // Invalid options and a size mismatch are refused.
  MarkerDetectorOptions bad;
  bad.edge_samples = 2;
  EXPECT_THROW(detectMapMarkers(img, map, cam, bad), InputError);
  EXPECT_THROW(detectMapMarkers(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), map, cam), InputError);
}

// The fast search (quadrilaterals on the 1/8 level, bits and corners at full resolution) against
// the thorough one (OpenCV's detector on the 1/4 level), and its fall-backs: an occluded marker
// that the map predicts in view, markers too small for the coarse level, and markers too small for
// the 1/4 level (searched at full resolution).
TEST(MarkerDetector, CoarseSearchMatchesTheThoroughSearchAndFallsBack) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_c");
  // A sheet with a 5-cm white margin: on an A4 sheet map c's outer markers are 3 mm from the
  // sheet's edge, which at 7 m (3 px) biases their outer edges by ~0.2 px.
  const MarkerMapTexture texture(map, MarkerMapTexture::sheetBounds(0.31, 0.31));
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2;
  auto render = [&](double distance, const Pose** truth_out = nullptr) {
    static Pose truth;
    truth =
        targetPoseAt(cam, Eigen::Vector3d::Zero(), {1100, 1050}, distance, fromRollPitchYaw(M_PI + 0.15, -0.1, 0.3));
    if (truth_out) *truth_out = &truth;
    return renderPlanarTarget(cam, texture, truth, ro);
  };
  auto cornerError = [&](const MarkerDetections& d, const Pose& truth) {
    double worst = 0;
    for (const auto& m : d.markers) {
      const auto obj = map.cornersInMap(static_cast<std::size_t>(m.map_index));
      for (int k = 0; k < 4; ++k) worst = std::max(worst, (m.corners_px[k] - cam.project(truth * obj[k])).norm());
    }
    return worst;
  };
  const Pose* truth = nullptr;
  const cv::Mat img = render(1.1, &truth);
  const MarkerDetections fast = detectMapMarkers(img, map, cam);
  EXPECT_TRUE(fast.used_coarse_search);
  EXPECT_EQ(fast.downscale, 8);
  MarkerDetectorOptions thorough_options;
  thorough_options.coarse_size = 0;
  const MarkerDetections thorough = detectMapMarkers(img, map, cam, thorough_options);
  EXPECT_FALSE(thorough.used_coarse_search);
  ASSERT_EQ(fast.markers.size(), 9u);
  ASSERT_EQ(thorough.markers.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(fast.markers[i].id, thorough.markers[i].id);
    for (int k = 0; k < 4; ++k)
      EXPECT_LT((fast.markers[i].corners_px[k] - thorough.markers[i].corners_px[k]).norm(), 0.02);
  }
  EXPECT_LT(cornerError(fast, *truth), 0.1);

  // One marker covered by a grey patch: the map predicts it in view, it fails there, so the
  // thorough search runs and reports the other eight.
  cv::Mat occluded = img.clone();
  {
    const auto obj = map.cornersInMap(4);
    std::vector<cv::Point> poly;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d q = cam.project(*truth * obj[k]);
      poly.emplace_back(static_cast<int>(q.x()), static_cast<int>(q.y()));
    }
    cv::fillConvexPoly(occluded, poly, cv::Scalar(128));
  }
  const MarkerDetections partial = detectMapMarkers(occluded, map, cam);
  EXPECT_FALSE(partial.used_coarse_search);
  EXPECT_EQ(partial.markers.size(), 8u);
  for (const auto& m : partial.markers) EXPECT_NE(m.id, map.markers[4].id);

  // At 3.5 m the 6-cm markers are ~125 px wide: too small for the 1/8 level, found at 1/4.
  const MarkerDetections far = detectMapMarkers(render(3.5, &truth), map, cam);
  EXPECT_FALSE(far.used_coarse_search);
  EXPECT_EQ(far.downscale, 4);
  EXPECT_EQ(far.markers.size(), 9u);
  EXPECT_LT(cornerError(far, *truth), 0.1);
  // At 7 m (~65 px) only the full-resolution search finds them.
  const MarkerDetections very_far = detectMapMarkers(render(7.0, &truth), map, cam);
  EXPECT_EQ(very_far.downscale, 1);
  EXPECT_EQ(very_far.markers.size(), 9u);
  EXPECT_LT(cornerError(very_far, *truth), 0.1);
}

}  // namespace
}  // namespace armcal
