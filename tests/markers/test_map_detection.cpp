// detectMapWithPose on a rendered map at a known pose (the pose is the truth's), and on an image
// without the map (no pose, status map_not_found).
#include <gtest/gtest.h>

#include "armcal/markers/map_detection.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"

namespace armcal {
namespace {

TEST(MapDetection, RenderedMapGivesItsPoseAndAnEmptyImageNone) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_c");
  const Pose truth =
      targetPoseAt(cam, Eigen::Vector3d::Zero(), {1200, 1000}, 1.1, fromRollPitchYaw(M_PI + 0.1, 0.05, 0.1));
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2;
  const cv::Mat img =
      renderPlanarTarget(cam, MarkerMapTexture(map, MarkerMapTexture::sheetBounds(0.21, 0.297)), truth, ro);
  const MapDetection d = detectMapWithPose(img, map, cam);
  EXPECT_EQ(d.detections.markers.size(), map.markers.size());
  ASSERT_TRUE(d.map_pose.has_value());
  EXPECT_EQ(d.status(), "ok");
  EXPECT_TRUE(d.map_pose_error.empty());
  EXPECT_LT((d.map_pose->cam_T_map.translation() - truth.translation()).norm(), 1e-3);
  EXPECT_LT(rotationAngleBetween(d.map_pose->cam_T_map.rotation(), truth.rotation()), 1e-3);

  const MapDetection none = detectMapWithPose(cv::Mat(img.size(), CV_8UC1, cv::Scalar(128)), map, cam);
  EXPECT_TRUE(none.detections.markers.empty());
  EXPECT_FALSE(none.map_pose.has_value());
  EXPECT_EQ(none.status(), "map_not_found");
}

}  // namespace
}  // namespace armcal
