// Detection without a map: every marker of the dictionary in a rendered photograph, both IPPE
// poses and the camera in each marker's frame against the rendered truth; ids seen twice dropped;
// sizes per id; bad input.
#include <gtest/gtest.h>

#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/free_markers.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "support/marker_scenes.hpp"

namespace armcal {
namespace {

TEST(FreeMarkers, EveryMarkerWithBothPosesAgainstTheTruth) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_a");
  const MarkerMapTexture tex(map);
  const Pose cam_T_map = test::lookAt({0.35, 0.2, 1.3}, {0, 0, 0}, 0.3);
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2.0;
  const cv::Mat img = renderPlanarTarget(cam, tex, cam_T_map, ro);
  MarkerSizes sizes;
  sizes.default_side = 0.08;
  sizes.per_id[19] = 0.04;  // declared half size: its pose comes out at half the distance
  const FreeMarkerDetections d = detectFreeMarkers(img, *map.dictionary, sizes, cam);
  ASSERT_EQ(d.markers.size(), 6u);
  EXPECT_TRUE(d.rejected.empty());
  for (const FreeMarker& m : d.markers) {
    ASSERT_TRUE(m.has_pose);
    const Pose truth = cam_T_map * map.mapTMarker(static_cast<std::size_t>(map.indexOf(m.id)));
    const Eigen::Vector3d marker_p_cam = truth.inverse().translation();
    if (m.id == 19) {
      EXPECT_NEAR(m.side, 0.04, 1e-15);
      EXPECT_NEAR(m.marker_p_cam[0].norm(), marker_p_cam.norm() / 2, 2e-3);
      continue;
    }
    // The better candidate is the truth (a 40 degree view of 8 cm markers is not ambiguous).
    EXPECT_LT((m.marker_p_cam[0] - marker_p_cam).norm(), 5e-3) << m.id;
    EXPECT_LT(rotationAngleBetween(m.pose.cam_T_marker[0].linear(), truth.linear()) * 180 / M_PI, 0.5) << m.id;
    EXPECT_GT(m.pose.reprojection_rms_px[1], m.pose.reprojection_rms_px[0]);
    // The second candidate's camera position is the mirror image: as far away, elsewhere.
    EXPECT_NEAR(m.marker_p_cam[1].norm(), marker_p_cam.norm(), 0.02 * marker_p_cam.norm()) << m.id;
  }
  const nlohmann::json j = freeMarkerDetectionsJson(d);
  ASSERT_EQ(j["markers"].size(), 6u);
  EXPECT_EQ(j["markers"][0]["cam_T_marker"].size(), 2u);
  EXPECT_EQ(j["markers"][0]["cam_T_marker"][1]["marker_p_cam"].size(), 3u);
  // Unknown side: corners, no pose.
  MarkerSizes only;
  only.per_id[14] = 0.08;
  const FreeMarkerDetections d2 = detectFreeMarkers(img, *map.dictionary, only, cam);
  ASSERT_EQ(d2.markers.size(), 6u);
  for (const auto& m : d2.markers) EXPECT_EQ(m.has_pose, m.id == 14);
  EXPECT_TRUE(freeMarkerDetectionsJson(d2)["markers"][1]["cam_T_marker"].is_null());
}

TEST(FreeMarkers, AnIdSeenTwiceIsDroppedWithTheReason) {
  const CameraModel cam = paperBaslerCamera();
  MarkerMap one = markerMapPreset("paper_c");
  one.markers.resize(1);  // id 1 alone, with a 2 cm white margin
  const MarkerMapTexture tex(one, 0.02);
  const Pose left = test::lookAt({0.05, 0, 1.0}, {0.05, 0, 0}), right = test::lookAt({-0.05, 0, 1.0}, {-0.05, 0, 0});
  const MarkerMap other = markerMapPreset("paper_a");
  const MarkerMapTexture tex_a(other);
  const cv::Mat img = renderPlanarScene(
      cam, {{&tex, left}, {&tex, right}, {&tex_a, test::lookAt({0, -0.3, 1.4}, {0, -0.3, 0})}}, RenderOptions{});
  MarkerSizes s;
  s.default_side = 0.06;
  const FreeMarkerDetections d = detectFreeMarkers(img, *one.dictionary, s, cam);
  ASSERT_EQ(d.rejected.size(), 2u);
  EXPECT_EQ(d.rejected[0].id, 1);
  EXPECT_NE(d.rejected[0].reason.find("id 1 seen 2 times"), std::string::npos) << d.rejected[0].reason;
  for (const auto& m : d.markers) EXPECT_NE(m.id, 1);
}

TEST(FreeMarkers, BadInput) {
  const CameraModel cam = paperBaslerCamera();
  const auto dict = loadDictionary("DICT_6X6_250");
  MarkerSizes s;
  s.default_side = -1;
  EXPECT_THROW(detectFreeMarkers(cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(128)), *dict, s, cam), InputError);
  s.default_side = 0.05;
  s.per_id[3] = 20;
  std::string why;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("id 3"), std::string::npos);
  s.per_id.clear();
  EXPECT_THROW(detectFreeMarkers(cv::Mat(10, 10, CV_8UC1), *dict, s, cam), InputError);
  EXPECT_TRUE(
      detectFreeMarkers(cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(128)), *dict, s, cam).markers.empty());
}

}  // namespace
}  // namespace armcal
