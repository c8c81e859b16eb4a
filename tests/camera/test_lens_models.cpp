// The lens models beyond brown (rational, rational + thin prism, fisheye): projection against
// OpenCV's own (independent truth), unproject∘project over the whole image, derivative checks of the
// distortion (Jets and the analytic brown Jacobian against central differences), the brown path
// bit for bit, and camera files of every model in both flavours (OpenCV YAML, ROS camera_info).
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <fstream>
#include <opencv2/calib3d.hpp>
#include <random>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/camera/undistort.hpp"
#include "armcal/core/error.hpp"
#include "support/lens_cameras.hpp"
#include "support/test_support.hpp"

using namespace armcal;
using armcal::test::fisheyeCamera;
using armcal::test::rationalCamera;
namespace fs = std::filesystem;

namespace {

std::vector<cv::Point3d> randomRays(int n, double half_angle, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> a(0, 2 * M_PI), t(0, half_angle), z(0.5, 2.0);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < n; ++i) {
    const double th = t(rng), ph = a(rng), Z = z(rng);
    pts.emplace_back(std::tan(th) * std::cos(ph) * Z, std::tan(th) * std::sin(ph) * Z, Z);
  }
  return pts;
}

double worstAgainstOpenCV(const CameraModel& cam, const std::vector<cv::Point3d>& pts) {
  std::vector<cv::Point2d> ref;
  if (cam.lens == LensModel::kFisheye) {
    cv::fisheye::projectPoints(pts, ref, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.cameraMatrix(), cam.distCoeffs());
  } else {
    cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.cameraMatrix(), cam.distCoeffs(), ref);
  }
  double worst = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d q = cam.project({pts[i].x, pts[i].y, pts[i].z});
    worst = std::max(worst, (q - Eigen::Vector2d(ref[i].x, ref[i].y)).norm());
  }
  return worst;
}

void expectRoundTrip(const CameraModel& cam) {
  double worst_px = 0;
  for (int v = 0; v <= 32; ++v) {
    for (int u = 0; u <= 32; ++u) {
      const Eigen::Vector2d q(-0.5 + u * cam.width / 32.0, -0.5 + v * cam.height / 32.0);
      const Unprojection un = cam.unproject(q);
      ASSERT_TRUE(un.converged) << lensModelName(cam.lens) << " pixel " << q.transpose();
      worst_px = std::max(worst_px, (cam.projectNormalized(un.xy) - q).norm());
    }
  }
  EXPECT_LT(worst_px, 1e-8) << lensModelName(cam.lens);
}

// distortionJacobian against central differences of projectNormalized.
double jacobianError(const CameraModel& cam, const Eigen::Vector2d& xy) {
  const double h = 1e-6;
  Eigen::Matrix2d N;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e(k) = h;
    Eigen::Vector2d d = (cam.projectNormalized(xy + e) - cam.projectNormalized(xy - e)) / (2 * h);
    N.col(k) = Eigen::Vector2d(d.x() / cam.fx, d.y() / cam.fy);
  }
  return (cam.distortionJacobian(xy) - N).cwiseAbs().maxCoeff() / std::max(1.0, N.cwiseAbs().maxCoeff());
}

fs::path writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

void expectSameCamera(const CameraModel& a, const CameraModel& b) {
  EXPECT_EQ(a.lens, b.lens);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.fy, b.fy);
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_EQ(a.cy, b.cy);
  for (int i = 0; i < kMaxLensCoefficients; ++i) EXPECT_EQ(a.dist[i], b.dist[i]) << i;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LensModels, ProjectionMatchesOpenCV) {
  // OpenCV's projectPoints (8 and 12 coefficients) and fisheye::projectPoints are the truth.
  EXPECT_LT(worstAgainstOpenCV(rationalCamera(false), randomRays(500, 0.87, 1)), 1e-9);
  EXPECT_LT(worstAgainstOpenCV(rationalCamera(true), randomRays(500, 0.87, 2)), 1e-9);
  EXPECT_LT(worstAgainstOpenCV(fisheyeCamera(), randomRays(500, 1.22, 3)), 1e-9);  // to 70° off axis
}

TEST(LensModels, BrownThroughTheModelSwitchIsBitIdentical) {
  const CameraModel cam = paperBaslerCamera();
  const auto K = cam.intrinsics();
  for (const auto& p : randomRays(200, 0.18, 4)) {
    const double P[3] = {p.x, p.y, p.z};
    double old_q[2], new_q[2];
    projectToPixel(K.data(), cam.dist.data(), P, old_q);  // the original 5-coefficient template
    projectToPixel(LensModel::kBrown, K.data(), cam.dist.data(), P, new_q);
    EXPECT_EQ(old_q[0], new_q[0]);
    EXPECT_EQ(old_q[1], new_q[1]);
    const Eigen::Vector2d q = cam.project({p.x, p.y, p.z});
    EXPECT_EQ(q.x(), old_q[0]);
    EXPECT_EQ(q.y(), old_q[1]);
  }
  EXPECT_EQ(cam.distCoeffs().cols, 5);
  EXPECT_EQ(cam.coefficients().size(), 5u);
}

TEST(LensModels, UnprojectInvertsProjectOverTheWholeImage) {
  expectRoundTrip(rationalCamera(false));
  expectRoundTrip(rationalCamera(true));
  expectRoundTrip(fisheyeCamera());
  // A pixel at 90° or beyond has no pinhole coordinates.
  CameraModel wide = fisheyeCamera();
  wide.dist = {0, 0, 0, 0};
  EXPECT_FALSE(wide.unproject({wide.cx + wide.fx * 1.58, wide.cy}).converged);
}

TEST(LensModels, DistortionJacobianMatchesNumericDerivatives) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const CameraModel& cam : {rationalCamera(false), rationalCamera(true), fisheyeCamera(), paperBaslerCamera()}) {
    const double range = cam.lens == LensModel::kFisheye ? 1.6 : (cam.lens == LensModel::kBrown ? 0.18 : 0.9);
    double worst = 0;
    for (int i = 0; i < 200; ++i) worst = std::max(worst, jacobianError(cam, {range * u(rng), range * u(rng)}));
    EXPECT_LT(worst, 1e-7) << lensModelName(cam.lens);
  }
  // At the optical axis (fisheye: the r → 0 limit) the Jacobian is the identity plus tangential terms.
  EXPECT_LT((fisheyeCamera().distortionJacobian({0, 0}) - Eigen::Matrix2d::Identity()).norm(), 1e-15);
  EXPECT_LT(jacobianError(fisheyeCamera(), {1e-9, -2e-9}), 1e-6);
}

TEST(LensModels, CoefficientDerivativesMatchNumericDerivatives) {
  // The Jets Ceres sees: ∂q/∂(fx fy cx cy, dist) against central differences, every model.
  using Jet = ceres::Jet<double, 4 + kMaxLensCoefficients>;
  for (const CameraModel& cam : {rationalCamera(false), rationalCamera(true), fisheyeCamera(), paperBaslerCamera()}) {
    const int n = lensCoefficientCount(cam.lens);
    for (const auto& p : randomRays(20, cam.lens == LensModel::kBrown ? 0.15 : 0.9, 6)) {
      const auto K = cam.intrinsics();
      Jet Kj[4], Dj[kMaxLensCoefficients], Pj[3] = {Jet(p.x), Jet(p.y), Jet(p.z)}, q[2];
      for (int i = 0; i < 4; ++i) Kj[i] = Jet(K[static_cast<std::size_t>(i)], i);
      for (int i = 0; i < kMaxLensCoefficients; ++i) Dj[i] = Jet(cam.dist[static_cast<std::size_t>(i)], 4 + i);
      projectToPixel(cam.lens, Kj, Dj, Pj, q);
      for (int k = 0; k < 4 + n; ++k) {
        const double h = k < 4 ? 1e-4 : 1e-7;
        CameraModel a = cam, b = cam;
        double* pa = k < 4 ? (&a.fx + k) : &a.dist[static_cast<std::size_t>(k - 4)];
        double* pb = k < 4 ? (&b.fx + k) : &b.dist[static_cast<std::size_t>(k - 4)];
        *pa += h;
        *pb -= h;
        const Eigen::Vector2d d = (a.project({p.x, p.y, p.z}) - b.project({p.x, p.y, p.z})) / (2 * h);
        const double scale = std::max(1.0, d.cwiseAbs().maxCoeff());
        EXPECT_NEAR(q[0].v(k), d.x(), 1e-5 * scale) << lensModelName(cam.lens) << " parameter " << k;
        EXPECT_NEAR(q[1].v(k), d.y(), 1e-5 * scale) << lensModelName(cam.lens) << " parameter " << k;
      }
    }
  }
}

TEST(LensModels, OpenCvMatricesCarryTheModel) {
  for (const CameraModel& cam : {rationalCamera(false), rationalCamera(true), fisheyeCamera()}) {
    const cv::Mat D = cam.distCoeffs();
    EXPECT_EQ(D.cols, lensCoefficientCount(cam.lens));
    const CameraModel back = CameraModel::fromOpenCV(cam.cameraMatrix(), D, cam.lens, cam.width, cam.height, "test");
    expectSameCamera(back, cam);
  }
  // Without a model the count decides, as in OpenCV: 8 rational, 12 rational+prism, 14 with zero tilt.
  const CameraModel r = rationalCamera(false);
  EXPECT_EQ(CameraModel::fromOpenCV(r.cameraMatrix(), r.distCoeffs(), r.width, r.height, "t").lens,
            LensModel::kRational);
  cv::Mat D14 = cv::Mat::zeros(1, 14, CV_64F);
  rationalCamera(true).distCoeffs().copyTo(D14.colRange(0, 12));
  EXPECT_EQ(CameraModel::fromOpenCV(r.cameraMatrix(), D14, r.width, r.height, "t").lens, LensModel::kRationalPrism);
  D14.at<double>(13) = 0.01;
  EXPECT_NE(errorOf([&] { CameraModel::fromOpenCV(r.cameraMatrix(), D14, r.width, r.height, "t"); }).find("tilted"),
            std::string::npos);
  // 8 values whose k4..k6 are zero: the brown camera, as armcal always read such files.
  cv::Mat D8 = cv::Mat::zeros(1, 8, CV_64F);
  D8.at<double>(0) = -0.2;
  EXPECT_EQ(CameraModel::fromOpenCV(r.cameraMatrix(), D8, r.width, r.height, "t").lens, LensModel::kBrown);
  // A fisheye needs exactly 4.
  EXPECT_NE(errorOf([&] {
              CameraModel::fromOpenCV(r.cameraMatrix(), D8, LensModel::kFisheye, r.width, r.height, "cam.yaml");
            }).find("cam.yaml: distortion_coefficients: the fisheye model has 4 coefficients"),
            std::string::npos);
}

TEST(LensModels, CameraFilesRoundTripEveryModelAndFlavour) {
  const fs::path dir = armcal::test::scratchDir("lens_files");
  for (const CameraModel& cam : {paperBaslerCamera(), rationalCamera(false), rationalCamera(true), fisheyeCamera()}) {
    const std::string name = lensModelName(cam.lens) == "rational+prism" ? "prism" : lensModelName(cam.lens);
    const fs::path yaml = dir / (name + ".yaml");
    saveCamera(yaml, cam, {}, Overwrite::kRefuse);
    expectSameCamera(loadCamera(yaml), cam);
    // As OpenCV's calibration sample writes it: distortion_model is armcal's, fisheye_model OpenCV's.
    const std::string text = armcal::test::readFile(yaml);
    EXPECT_NE(text.find("distortion_model: " + lensModelName(cam.lens)), std::string::npos) << text;
    EXPECT_NE(text.find(cam.lens == LensModel::kFisheye ? "fisheye_model: 1" : "fisheye_model: 0"), std::string::npos);
    EXPECT_NE(text.find("armcal_format_version: 2"), std::string::npos);
    // cv::FileStorage reads it as OpenCV's tools would.
    cv::FileStorage fs(yaml.string(), cv::FileStorage::READ);
    cv::Mat D;
    fs["distortion_coefficients"] >> D;
    EXPECT_EQ(static_cast<int>(D.total()), lensCoefficientCount(cam.lens));
    if (cam.lens == LensModel::kRationalPrism) {
      EXPECT_NE(errorOf([&] { rosCameraInfoYaml(cam, {}); }).find("thin prism"), std::string::npos);
      continue;
    }
    const fs::path ros = writeText(dir / (name + "_ros.yaml"), rosCameraInfoYaml(cam, {}));
    expectSameCamera(loadCamera(ros), cam);
    EXPECT_NE(armcal::test::readFile(ros).find("distortion_model: " + rosDistortionModel(cam.lens)), std::string::npos);
  }
}

TEST(LensModels, RosCameraInfoModelsAreReadAsWritten) {
  const fs::path dir = armcal::test::scratchDir("lens_ros");
  const std::string head =
      "image_width: 1280\nimage_height: 960\ncamera_name: fish\n"
      "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [611.7, 0, 639.2, 0, 612.3, 481.4, 0, 0, 1]\n";
  const std::string tail =
      "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
      "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [611.7, 0, 639.2, 0, 0, 612.3, 481.4, 0, 0, 0, 1, 0]\n";
  // The case of issue 16: a fisheye camera_info (equidistant, 4 coefficients) was read as plumb_bob.
  const fs::path fish = writeText(dir / "fish.yaml", head +
                                                         "distortion_model: equidistant\n"
                                                         "distortion_coefficients:\n  rows: 1\n  cols: 4\n"
                                                         "  data: [-0.021, 0.0043, -0.0021, 0.00031]\n" +
                                                         tail);
  const CameraModel f = loadCamera(fish);
  expectSameCamera(f, fisheyeCamera());
  // ... so it projects as cv::fisheye does, not as a plumb_bob camera with those numbers.
  EXPECT_LT(worstAgainstOpenCV(f, randomRays(100, 1.0, 7)), 1e-9);
  const fs::path rat =
      writeText(dir / "rat.yaml", head +
                                      "distortion_model: rational_polynomial\n"
                                      "distortion_coefficients:\n  rows: 1\n  cols: 8\n"
                                      "  data: [0.42, -0.031, 0.0007, -0.0004, 0.0012, 0.71, 0.052, 0.0018]\n" +
                                      tail);
  EXPECT_EQ(loadCamera(rat).lens, LensModel::kRational);
  EXPECT_EQ(loadCamera(rat).dist[5], 0.71);
  const fs::path bad = writeText(dir / "bad.yaml", head +
                                                       "distortion_model: kannala_brandt\n"
                                                       "distortion_coefficients:\n  rows: 1\n  cols: 4\n"
                                                       "  data: [0, 0, 0, 0]\n" +
                                                       tail);
  const std::string e = errorOf([&] { loadCamera(bad); });
  EXPECT_NE(e.find(bad.string()), std::string::npos) << e;
  EXPECT_NE(e.find("'kannala_brandt' is not supported"), std::string::npos) << e;
  // An equidistant model with 5 numbers is refused, naming the model.
  const fs::path five = writeText(dir / "five.yaml", head +
                                                         "distortion_model: equidistant\n"
                                                         "distortion_coefficients:\n  rows: 1\n  cols: 5\n"
                                                         "  data: [0.1, 0, 0, 0, 0]\n" +
                                                         tail);
  EXPECT_NE(errorOf([&] { loadCamera(five); }).find("fisheye model has 4 coefficients"), std::string::npos);
  // No distortion_model: plumb_bob, as before.
  const fs::path old = writeText(dir / "old.yaml", head +
                                                       "distortion_coefficients:\n  rows: 1\n  cols: 5\n"
                                                       "  data: [-0.2, 0.05, 0, 0, 0]\n" +
                                                       tail);
  EXPECT_EQ(loadCamera(old).lens, LensModel::kBrown);
}

TEST(LensModels, CameraFileWithoutImageSizeNeedsTheSize) {
  const fs::path dir = armcal::test::scratchDir("lens_size");
  // OpenCV's tutorial camera files (e.g. tutorial_camera_charuco.yml) carry no image size.
  const fs::path f = writeText(dir / "tutorial.yml",
                               "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                               "   data: [ 611.7, 0., 639.2, 0., 612.3, 481.4, 0., 0., 1. ]\n"
                               "fisheye_model: 1\n"
                               "distortion_coefficients: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n"
                               "   data: [ -0.021, 0.0043, -0.0021, 0.00031 ]\n");
  const std::string e = errorOf([&] { loadCamera(f); });
  EXPECT_NE(e.find(f.string() + ": no image size"), std::string::npos) << e;
  EXPECT_NE(e.find("--image-size WxH"), std::string::npos) << e;
  const CameraModel c = loadCamera(f, nullptr, cv::Size(1280, 960));
  expectSameCamera(c, fisheyeCamera());  // fisheye_model: 1 read as OpenCV's sample writes it
  // A file with its own size must agree with the one given.
  const fs::path sized = dir / "sized.yaml";
  saveCamera(sized, c, {}, Overwrite::kRefuse);
  EXPECT_NO_THROW(loadCamera(sized, nullptr, cv::Size(1280, 960)));
  EXPECT_NE(errorOf([&] { loadCamera(sized, nullptr, cv::Size(640, 480)); }).find("--image-size gives 640x480"),
            std::string::npos);
  // An unknown distortion_model key is refused, naming it.
  const fs::path unknown = writeText(dir / "unknown.yml",
                                     "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                                     "distortion_model: \"division\"\n"
                                     "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                                     "   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
                                     "distortion_coefficients: !!opencv-matrix\n   rows: 1\n"
                                     "   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n");
  EXPECT_NE(errorOf([&] { loadCamera(unknown); }).find("'division' is not supported"), std::string::npos);
}

TEST(LensModels, UndistortionStraightensEveryModel) {
  // The undistorted image's camera has no distortion: a pixel p of the output sees the ray
  // K⁻¹ p, which the input camera projects to where the remap reads from.
  for (const CameraModel& cam : {rationalCamera(false), rationalCamera(true), fisheyeCamera()}) {
    const Undistorter u(cam);
    cv::Mat img(cam.height, cam.width, CV_8UC1);
    for (int v = 0; v < img.rows; ++v)
      for (int x = 0; x < img.cols; ++x) img.at<uchar>(v, x) = static_cast<uchar>((x / 16 + v / 16) % 2 ? 200 : 40);
    const cv::Mat out = u.apply(img);
    EXPECT_EQ(out.size(), img.size());
    EXPECT_EQ(u.outputCamera().lens, LensModel::kBrown);
    // Where a point of the output reads from: the input pixel of its ray.
    const CameraModel& o = u.outputCamera();
    const Eigen::Vector3d ray((700 - o.cx) / o.fx, (520 - o.cy) / o.fy, 1);
    const Eigen::Vector2d src = cam.project(ray);
    const cv::Point2i s(static_cast<int>(std::lround(src.x())), static_cast<int>(std::lround(src.y())));
    ASSERT_TRUE(s.inside(cv::Rect(0, 0, cam.width, cam.height)));
    // The checker square there (away from its edges) has the same grey.
    if (s.x % 16 > 3 && s.x % 16 < 12 && s.y % 16 > 3 && s.y % 16 < 12) {
      EXPECT_NEAR(out.at<uchar>(520, 700), img.at<uchar>(s.y, s.x), 2) << lensModelName(cam.lens);
    }
  }
}
