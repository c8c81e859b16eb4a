// ChArUco texture: OpenCV's own detector reads the rendered board — every marker id, and the
// ChArUco corners where the truth says they are.
#include <gtest/gtest.h>

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"
#include "armcal/sim/charuco_texture.hpp"
#include "armcal/sim/render_truth.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"

using namespace armcal;

TEST(CharucoTexture, OpenCVDetectsRenderedBoardAtTruth) {
  CameraModel cam;
  cam.width = 1280;
  cam.height = 960;
  cam.fx = cam.fy = 1100;
  cam.cx = 639.5;
  cam.cy = 479.5;
  cam.dist = {-0.15, 0.08, 0.0005, -0.0004, 0};
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250);
  const CharucoTexture board(5, 7, 0.04, 0.02, dict, 0.01);
  const PlaneBounds b = board.bounds();
  const Eigen::Vector3d centre(0.5 * (b.min_x + b.max_x), 0.5 * (b.min_y + b.max_y), 0);
  RenderOptions opt;
  opt.blur_sigma_px = 1.0;
  double sum = 0, mean_dx = 0, mean_dy = 0;
  int n = 0;
  // OpenCV 4.6's board frame: y down the board, z into it (printed face toward -z).
  for (const auto& rpy :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.4, 0.2, 0.3), Eigen::Vector3d(-0.3, -0.35, -0.5)}) {
    const Pose pose = targetPoseAt(cam, centre, {660, 470}, 0.55, fromRollPitchYaw(rpy[0], rpy[1], rpy[2]));
    const cv::Mat img = renderPlanarTarget(cam, board, pose, opt);
    const RenderTruth truth = computeRenderTruth(cam, pose, board.corners());
    for (const auto& p : truth.points) ASSERT_TRUE(p.visible);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(img, dict, corners, ids);
    std::vector<int> sorted_ids = ids, expected = board.markerIds();
    std::sort(sorted_ids.begin(), sorted_ids.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(sorted_ids, expected);
    // Marker corners in OpenCV's order land on the projected marker corners: a wrong orientation or
    // layout would be off by a whole cell (>= 10 px here); unrefined contour corners scatter ~1-2 px.
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const auto it = std::find(board.markerIds().begin(), board.markerIds().end(), ids[k]);
      const auto& obj = board.markerCorners()[static_cast<std::size_t>(it - board.markerIds().begin())];
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d q = cam.project(pose * Eigen::Vector3d(obj[c].x, obj[c].y, obj[c].z));
        EXPECT_LT(std::hypot(corners[k][c].x - q.x(), corners[k][c].y - q.y()), 2.5) << "marker " << ids[k];
      }
    }
    std::vector<cv::Point2f> ch;
    std::vector<int> ch_ids;
    cv::aruco::interpolateCornersCharuco(corners, ids, img, board.board(), ch, ch_ids);
    EXPECT_EQ(ch_ids.size(), truth.points.size());
    // OpenCV 4.6's interpolateCornersCharuco returns corners offset by (+0.5, +0.5) px from the
    // pixel-centre convention (measured here; the chessboard detector agrees with the same renderer to
    // 0.01 px, tests/sim/test_renderer.cpp). So check it for the id layout only, and the positions with
    // cornerSubPix started 1 px off the truth.
    for (std::size_t k = 0; k < ch_ids.size(); ++k) {
      const auto& q = truth.points[static_cast<std::size_t>(ch_ids[k])].q_px;
      const double dx = ch[k].x - q.x(), dy = ch[k].y - q.y();
      EXPECT_LT(std::hypot(dx - 0.5, dy - 0.5), 0.2) << "corner " << ch_ids[k];
      mean_dx += dx;
      mean_dy += dy;
    }
    std::vector<cv::Point2f> refined;
    for (const auto& p : truth.points) refined.emplace_back(float(p.q_px.x() + 0.7), float(p.q_px.y() - 0.7));
    cv::cornerSubPix(img, refined, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    for (std::size_t k = 0; k < refined.size(); ++k) {
      const double e = std::hypot(refined[k].x - truth.points[k].q_px.x(), refined[k].y - truth.points[k].q_px.y());
      EXPECT_LT(e, 0.1) << "corner " << k;
      sum += e;
      ++n;
    }
  }
  ASSERT_GT(n, 0);
  std::cout << "charuco corners (cornerSubPix) vs truth: mean " << sum / n << " px over " << n
            << "; interpolateCornersCharuco offset (" << mean_dx / n << ", " << mean_dy / n << ") px\n";
  EXPECT_LT(sum / n, 0.05);
}

TEST(CharucoTexture, RejectsBadGeometry) {
  auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_6X6_250);
  EXPECT_THROW(CharucoTexture(5, 7, 0.04, 0.05, dict, 0), InputError);
  EXPECT_THROW(CharucoTexture(1, 7, 0.04, 0.02, dict, 0), InputError);
  EXPECT_THROW(CharucoTexture(5, 7, 0.04, 0.02, nullptr, 0), InputError);
}
