// Synthetic end-to-end accuracy of detection, single-marker poses and the map pose against the
// renderer's exact truth, side by side with OpenCV's plain pipeline on the same images (issue 3
// item 7): detectMarkers + CORNER_REFINE_SUBPIX, estimatePoseSingleMarkers, iterative solvePnP.
// The paper's geometry: its Basler camera, maps a and c at 1.0–1.2 m, blur σ 0.6–1.2 px, noise σ 2.
#include <gtest/gtest.h>

#include <iostream>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <random>

#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

struct View {
  cv::Mat image;
  Pose cam_T_map;
};

std::vector<View> renderViews(const MarkerMap& map, const CameraModel& cam, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const MarkerMapTexture texture(map, MarkerMapTexture::sheetBounds(0.210, 0.297));
  std::vector<View> views;
  for (int i = 0; i < count; ++i) {
    const double distance = 1.1 + 0.1 * u(rng);
    // Facing the camera (map z toward it), tilted by up to ~15°, turned in-plane by up to ±10°.
    const Eigen::Matrix3d R = fromRollPitchYaw(M_PI + 0.25 * u(rng), 0.25 * u(rng), 0.17 * u(rng));
    const Eigen::Vector2d q(cam.cx + 150 * u(rng), cam.cy + 60 * u(rng));
    View v;
    v.cam_T_map = targetPoseAt(cam, Eigen::Vector3d::Zero(), q, distance, R);
    RenderOptions ro;
    ro.blur_sigma_px = 0.9 + 0.3 * u(rng);
    ro.noise_sigma = 2.0;
    ro.noise_seed = seed * 1000 + static_cast<std::uint64_t>(i);
    v.image = renderPlanarTarget(cam, texture, v.cam_T_map, ro);
    views.push_back(v);
  }
  return views;
}

// Markers whose four corners project at least 3 px inside the image (map a, 27 cm tall, does not
// fit the paper camera's 26-cm field at 1.0 m: its top or bottom row is then partly outside).
std::size_t markersInView(const MarkerMap& map, const CameraModel& cam, const Pose& cam_T_map) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < map.markers.size(); ++i) {
    bool in = true;
    for (const auto& p : map.cornersInMap(i)) {
      const Eigen::Vector2d q = cam.project(cam_T_map * p);
      in = in && q.x() > 2.5 && q.y() > 2.5 && q.x() < cam.width - 3.5 && q.y() < cam.height - 3.5;
    }
    n += in;
  }
  return n;
}

struct Errors {
  double corner_px = 0;     // mean |detected − truth| over corners
  int corners = 0;
  double neighbour_pct = 0; // mean |measured − true| / true · 100 over neighbour pairs and views
  int pairs = 0;
  double position_mm = 0;   // mean |map_p_cam − truth| over views
  int views = 0;
  int markers_found = 0;
};

// Accumulates one view's errors of a pipeline given its corners per id and cam_T_marker per id.
void accumulate(const MarkerMap& map, const CameraModel& cam, const View& v, const std::map<int, MarkerCorners>& corners,
                const std::map<int, Pose>& cam_T_marker, const Pose& cam_T_map, Errors* e) {
  for (const auto& [id, c] : corners) {
    const auto obj = map.cornersInMap(static_cast<std::size_t>(map.indexOf(id)));
    for (int k = 0; k < 4; ++k) {
      e->corner_px += (c[k] - cam.project(v.cam_T_map * obj[k])).norm();
      ++e->corners;
    }
  }
  e->markers_found += static_cast<int>(corners.size());
  for (const MarkerNeighbour& n : markerNeighbours(map)) {
    auto a = cam_T_marker.find(n.id_a), b = cam_T_marker.find(n.id_b);
    if (a == cam_T_marker.end() || b == cam_T_marker.end()) continue;
    const double measured = (a->second.translation() - b->second.translation()).norm();
    e->neighbour_pct += std::abs(measured - n.distance) / n.distance * 100;
    ++e->pairs;
  }
  e->position_mm += (cam_T_map.inverse().translation() - v.cam_T_map.inverse().translation()).norm() * 1000;
  ++e->views;
}

void finish(Errors* e) {
  e->corner_px /= std::max(1, e->corners);
  e->neighbour_pct /= std::max(1, e->pairs);
  e->position_mm /= std::max(1, e->views);
}

class DetectAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(DetectAccuracy, BeatsOpenCvOnRenderedPaperViews) {
  const MarkerMap map = markerMapPreset(GetParam());
  const CameraModel cam = paperBaslerCamera();
  const auto views = renderViews(map, cam, 5, GetParam() == "paper_a" ? 11 : 12);
  Errors ours, cv_plain;
  const cv::Mat K = cam.cameraMatrix(), D = cam.distCoeffs();
  for (const View& v : views) {
    // armcal
    const MarkerDetections d = detectMapMarkers(v.image, map, cam);
    const std::size_t in_view = markersInView(map, cam, v.cam_T_map);
    ASSERT_GE(in_view, 3u);
    ASSERT_EQ(d.markers.size(), in_view);
    const MapPose mp = estimateMapPose(d.markers, map, cam);
    EXPECT_TRUE(mp.rejected.empty());
    std::map<int, MarkerCorners> corners;
    std::map<int, Pose> poses;
    for (const auto& m : d.markers) {
      corners[m.id] = m.corners_px;
      poses[m.id] = m.pose.cam_T_marker[0];
    }
    accumulate(map, cam, v, corners, poses, mp.cam_T_map, &ours);
    // OpenCV's plain pipeline on the same image
    auto params = cv::aruco::DetectorParameters::create();
    params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    std::vector<std::vector<cv::Point2f>> cvc;
    std::vector<int> ids;
    cv::aruco::detectMarkers(v.image, map.dictionary, cvc, ids, params);
    std::vector<cv::Vec3d> rvecs, tvecs;
    cv::aruco::estimatePoseSingleMarkers(cvc, static_cast<float>(map.markers[0].size), K, D, rvecs, tvecs);
    std::map<int, MarkerCorners> cv_corners;
    std::map<int, Pose> cv_poses;
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const int idx = map.indexOf(ids[i]);
      if (idx < 0) continue;
      MarkerCorners c;
      const auto o = map.cornersInMap(static_cast<std::size_t>(idx));
      for (int k = 0; k < 4; ++k) {
        c[k] = {cvc[i][k].x, cvc[i][k].y};
        obj.emplace_back(o[k].x(), o[k].y(), o[k].z());
        img.emplace_back(cvc[i][k].x, cvc[i][k].y);
      }
      cv_corners[ids[i]] = c;
      cv_poses[ids[i]] = fromRvecTvec(rvecs[i], tvecs[i]);
    }
    ASSERT_EQ(cv_corners.size(), in_view) << "OpenCV missed markers";
    cv::Vec3d rvec, tvec;
    cv::solvePnP(obj, img, K, D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    accumulate(map, cam, v, cv_corners, cv_poses, fromRvecTvec(rvec, tvec), &cv_plain);
  }
  finish(&ours);
  finish(&cv_plain);
  std::cout << "  " << GetParam() << " corner error: armcal " << ours.corner_px << " px, OpenCV subpix "
            << cv_plain.corner_px << " px\n  neighbour distance error: armcal " << ours.neighbour_pct
            << " %, OpenCV " << cv_plain.neighbour_pct << " %\n  camera position error: armcal "
            << ours.position_mm << " mm, OpenCV " << cv_plain.position_mm << " mm\n";
  EXPECT_LE(ours.corner_px, 0.05);
  EXPECT_LE(ours.neighbour_pct, 0.25 * cv_plain.neighbour_pct);
  EXPECT_LE(ours.position_mm, 0.25 * cv_plain.position_mm);
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, DetectAccuracy, ::testing::Values("paper_a", "paper_c"));

}  // namespace
}  // namespace armcal
