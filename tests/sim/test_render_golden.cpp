// The plain renderer is unchanged by the image-formation models: renders with the default models
// hash to the values the renderer gave before the models existed (recorded from commit 65086d6 by
// this same test). Any change to the plain path's pixels fails here; every accuracy test of the
// tree (markers, camera, calibration) relies on it.
#include <gtest/gtest.h>

#include <cstdint>

#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"

using namespace armcal;

namespace {

std::uint64_t fnv1a(const cv::Mat& img) {
  std::uint64_t h = 1469598103934665603ULL;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      h ^= img.at<uchar>(v, u);
      h *= 1099511628211ULL;
    }
  return h;
}

}  // namespace

TEST(RenderGolden, DefaultModelsReproduceThePlainRenderer) {
  const CameraModel cam = paperBaslerCamera();
  const ChessboardTexture board(6, 8, 0.020, 0.010);
  RenderOptions a;
  a.blur_sigma_px = 1.2;
  a.noise_sigma = 2;
  a.noise_seed = 5;
  const Pose board_pose =
      targetPoseAt(cam, Eigen::Vector3d(0.05, 0.07, 0), {1100, 900}, 1.1, fromRollPitchYaw(0.45, -0.1, 0.2));
  const std::uint64_t h_board = fnv1a(renderPlanarTarget(cam, board, board_pose, a));

  const MarkerMap map = markerMapPreset("paper_c");
  const MarkerMapTexture sheet(map, MarkerMapTexture::sheetBounds(0.210, 0.297));
  RenderOptions b;
  b.blur_sigma_px = 0.9;
  b.noise_sigma = 2;
  b.noise_seed = 12000;
  b.edge_samples = 8;
  const Pose map_pose = targetPoseAt(cam, Eigen::Vector3d::Zero(), {cam.cx + 40, cam.cy - 30}, 1.1,
                                     fromRollPitchYaw(M_PI + 0.2, -0.15, 0.1));
  const std::uint64_t h_map = fnv1a(renderPlanarTarget(cam, sheet, map_pose, b));

  RenderOptions c;  // no blur, no noise
  const std::uint64_t h_sharp = fnv1a(renderPlanarTarget(cam, sheet, map_pose, c));

  EXPECT_EQ(h_board, 1455389350756317165ULL);
  EXPECT_EQ(h_map, 5599889959365940414ULL);
  EXPECT_EQ(h_sharp, 7206488919705618539ULL);
}
