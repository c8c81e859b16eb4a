// Tier 1 (property round trips) and tier 2 (derivatives) for the camera model.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/error.hpp"
#include "support/test_support.hpp"

using armcal::CameraModel;

namespace {

// Round trip unproject∘project over a dense grid of the whole image, corners included.
void expectRoundTrip(const CameraModel& cam) {
  double worst_px = 0;
  for (int v = 0; v <= 40; ++v) {
    for (int u = 0; u <= 40; ++u) {
      // -0.5 .. size-0.5: the outer edges of the edge pixels (pixel-centre convention).
      const Eigen::Vector2d q(-0.5 + u * cam.width / 40.0, -0.5 + v * cam.height / 40.0);
      const armcal::Unprojection un = cam.unproject(q);
      ASSERT_TRUE(un.converged) << "pixel " << q.transpose();
      EXPECT_LT(un.residual, 1e-12);
      const Eigen::Vector2d back = cam.projectNormalized(un.xy);
      worst_px = std::max(worst_px, (back - q).norm());
    }
  }
  EXPECT_LT(worst_px, 1e-8);
}

}  // namespace

TEST(CameraModel, RoundTripPaperCameraWholeImage) { expectRoundTrip(armcal::paperBaslerCamera()); }

TEST(CameraModel, RoundTripNoDistortionAndStrongBarrel) {
  CameraModel cam = armcal::paperBaslerCamera();
  cam.dist = {0, 0, 0, 0, 0};
  expectRoundTrip(cam);
  CameraModel wide;  // a wide lens like OpenCV's left01..14 camera
  wide.width = 640;
  wide.height = 480;
  wide.fx = wide.fy = 536;
  wide.cx = 342;
  wide.cy = 236;
  wide.dist = {-0.265, -0.047, 0.0018, -0.00033, 0.25};
  expectRoundTrip(wide);
}

TEST(CameraModel, ProjectMatchesOpenCV) {
  const CameraModel cam = armcal::paperBaslerCamera();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.18, 0.18), z(0.8, 1.6);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 200; ++i) {
    const double Z = z(rng);
    pts.emplace_back(xy(rng) * Z, xy(rng) * Z, Z);
  }
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.cameraMatrix(), cam.distCoeffs(), ref);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d q = cam.project({pts[i].x, pts[i].y, pts[i].z});
    EXPECT_NEAR(q.x(), ref[i].x, 1e-9);
    EXPECT_NEAR(q.y(), ref[i].y, 1e-9);
  }
}

TEST(CameraModel, JetDerivativeMatchesCentralDifference) {
  const CameraModel cam = armcal::paperBaslerCamera();
  using Jet = ceres::Jet<double, 3>;
  const double p[3] = {0.07, -0.04, 1.1};
  Jet pj[3] = {Jet(p[0], 0), Jet(p[1], 1), Jet(p[2], 2)};
  Jet K[4] = {Jet(cam.fx), Jet(cam.fy), Jet(cam.cx), Jet(cam.cy)};
  Jet D[5];
  for (int i = 0; i < 5; ++i) D[i] = Jet(cam.dist[i]);
  Jet q[2];
  armcal::projectToPixel(K, D, pj, q);
  for (int k = 0; k < 3; ++k) {
    const double h = 1e-6;
    Eigen::Vector3d a(p[0], p[1], p[2]), b = a;
    a[k] += h;
    b[k] -= h;
    const Eigen::Vector2d num = (cam.project(a) - cam.project(b)) / (2 * h);
    EXPECT_NEAR(q[0].v[k], num.x(), 1e-4 * std::max(1.0, std::abs(num.x())));
    EXPECT_NEAR(q[1].v[k], num.y(), 1e-4 * std::max(1.0, std::abs(num.y())));
  }
}

TEST(CameraIo, SaveLoadRoundTripAndReadableByFileStorage) {
  const auto dir = armcal::test::scratchDir("camio");
  const CameraModel cam = armcal::paperBaslerCamera();
  armcal::CameraFileInfo info;
  info.avg_reprojection_error = 0.38;
  const auto path = dir / "camera.yaml";
  armcal::saveCamera(path, cam, info, armcal::Overwrite::kRefuse);
  EXPECT_THROW(armcal::saveCamera(path, cam, info, armcal::Overwrite::kRefuse), armcal::InputError);

  cv::FileStorage fs(path.string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 2430);
  EXPECT_DOUBLE_EQ(K.at<double>(0, 0), 7567);
  EXPECT_DOUBLE_EQ(D.at<double>(0, 4), 51.3);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["avg_reprojection_error"]), 0.38);

  armcal::CameraFileInfo info2;
  const CameraModel back = armcal::loadCamera(path, &info2);
  EXPECT_EQ(back.height, 1984);
  EXPECT_DOUBLE_EQ(back.fy, 7590);
  EXPECT_DOUBLE_EQ(back.dist[1], -4.48);
  ASSERT_TRUE(info2.avg_reprojection_error.has_value());

  // ROS camera_info round trip.
  const auto ros = dir / "camera_info.yaml";
  armcal::writeTextAtomically(ros, armcal::rosCameraInfoYaml(cam, info), armcal::Overwrite::kRefuse);
  const CameraModel fromRos = armcal::loadCamera(ros);
  EXPECT_DOUBLE_EQ(fromRos.cx, 1239);
  EXPECT_DOUBLE_EQ(fromRos.dist[2], -2.89e-3);
}

TEST(CameraIo, MalformedFilesNameTheField) {
  const auto dir = armcal::test::scratchDir("bad");
  const auto p = dir / "bad.yaml";
  armcal::writeTextAtomically(p, "%YAML:1.0\nimage_width: 640\nimage_height: 480\n", armcal::Overwrite::kRefuse);
  try {
    armcal::loadCamera(p);
    FAIL() << "expected InputError";
  } catch (const armcal::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(armcal::loadCamera(dir / "missing.yaml"), armcal::InputError);
}

TEST(CameraIo, RealOpenCVCalibrationFileLoads) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const CameraModel cam = armcal::loadCamera(data / "chessboard-left" / "left_intrinsics.yml");
  EXPECT_NEAR(cam.fx, 535.916, 1e-3);
  EXPECT_NEAR(cam.cx, 342.283, 1e-3);
}
