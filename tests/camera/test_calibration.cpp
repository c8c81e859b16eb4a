// Camera calibration: synthetic end to end against rendered truth (tier 3) and golden real photos
// against OpenCV run in the same test and against published reference values (tier 4).
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "armcal/camera/calibration.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/camera/undistort.hpp"
#include "armcal/core/error.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/sim/chessboard_study.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/view_poses.hpp"
#include "support/test_support.hpp"

using namespace armcal;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> leftImages(const fs::path& data) {
  std::vector<fs::path> files;
  for (const char* n : {"01", "02", "03", "04", "05", "06", "07", "08", "09", "11", "12", "13", "14"}) {
    files.push_back(data / "chessboard-left" / (std::string("left") + n + ".jpg"));
  }
  return files;
}

}  // namespace

TEST(Calibration, SyntheticPaperCameraRecoversIntrinsics) {
  // 24 views of the paper's board (7x9 squares of 20 mm = 6x8 inner corners) through the paper's
  // camera at 1.0-1.5 m, blur 1.2 px, noise 2 grey levels; poses: the board's centre aimed in turn
  // at a 3x3 grid over the field (pulled in until the whole sheet is in view), tilted 14-40 deg
  // about a random in-plane axis, turned up to +-30 deg in-plane (calibrationViewPoses).
  ChessboardStudyOptions opt;
  ASSERT_EQ(opt.views, 24);
  const ChessboardStudyResult r = runChessboardStudy(opt);
  const CameraCalibrationResult& c = r.calibration;
  ASSERT_EQ(c.views_used, 24);
  EXPECT_LT(r.mean_corner_error_px, 0.05);
  EXPECT_LT(std::abs(c.camera.fx - r.truth.fx) / r.truth.fx, 1e-3);
  EXPECT_LT(std::abs(c.camera.fy - r.truth.fy) / r.truth.fy, 1e-3);
  EXPECT_LT(std::abs(c.camera.cx - r.truth.cx), 3 * c.std_dev[2]);
  EXPECT_LT(std::abs(c.camera.cy - r.truth.cy), 3 * c.std_dev[3]);
  EXPECT_GT(c.std_dev[2], 0);
  // The RMS equals the corner noise level: nothing systematic is left.
  EXPECT_LT(c.rms_px, 0.05);
  // Where the views saw corners, the recovered model maps rays to the same pixels as the truth.
  double worst = 0;
  for (const auto& v : r.views) {
    for (const auto& q : v.image_points) {
      const Unprojection un = r.truth.unproject(Eigen::Vector2d(q.x, q.y));
      worst = std::max(worst, (c.camera.projectNormalized(un.xy) - Eigen::Vector2d(q.x, q.y)).norm());
    }
  }
  // The solve reaches the least-squares minimum: with OpenCV's default SVD steps on the same corners
  // LM stalls in the weak k2-k3 direction (k3 stays near 0, the RMS above the minimum); armcal's LU
  // steps recover the lens's k2 = -4.48, k3 = 51.3 within their standard deviations, at a lower RMS.
  CameraCalibrationOptions svd = opt.calibration;
  svd.lu_solver = false;
  const CameraCalibrationResult s = calibrateCameraFromViews(r.views, CalibrationPattern::chessboard(6, 8, 0.02), svd);
  EXPECT_LT(c.rms_px, s.rms_px);
  EXPECT_LT(std::abs(c.camera.dist[1] - r.truth.dist[1]), 3 * c.std_dev[5]);
  EXPECT_LT(std::abs(c.camera.dist[4] - r.truth.dist[4]), 3 * c.std_dev[8]);
  EXPECT_LT(std::abs(c.camera.dist[0] - r.truth.dist[0]), 3 * c.std_dev[4]);
  EXPECT_GT(std::abs(s.camera.dist[4] - r.truth.dist[4]), 3 * c.std_dev[8]);  // the SVD solve does not get there
  for (int k = 0; k < 4; ++k) {  // the two agree on fx, fy, cx, cy well within their sigma
    const double a[4] = {c.camera.fx, c.camera.fy, c.camera.cx, c.camera.cy};
    const double b[4] = {s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy};
    EXPECT_LT(std::abs(a[k] - b[k]), 1.0 * c.std_dev[static_cast<std::size_t>(k)]) << k;
  }
  std::cout << "synthetic: k1 " << c.camera.dist[0] << " +- " << c.std_dev[4] << ", k2 " << c.camera.dist[1] << " +- "
            << c.std_dev[5] << ", k3 " << c.camera.dist[4] << " +- " << c.std_dev[8] << " (truth " << r.truth.dist[0]
            << ", " << r.truth.dist[1] << ", " << r.truth.dist[4] << "); OpenCV's default SVD steps: rms " << s.rms_px
            << ", k2 " << s.camera.dist[1] << ", k3 " << s.camera.dist[4] << ", cx " << s.camera.cx << "\n";
  std::cout << "synthetic: fx " << c.camera.fx << " +- " << c.std_dev[0] << ", fy " << c.camera.fy << " +- "
            << c.std_dev[1] << ", cx " << c.camera.cx << " +- " << c.std_dev[2] << ", cy " << c.camera.cy << " +- "
            << c.std_dev[3] << ", rms " << c.rms_px << ", corner error " << r.mean_corner_error_px
            << ", model difference over seen corners " << worst << " px\n";
  EXPECT_LT(worst, 2.0);
}

TEST(Calibration, StandardDeviationsMatchTheMonteCarloSpread) {
  // Exact projections of the paper's board through the paper's camera at 12 calibration poses, plus
  // Gaussian noise of 0.05 px, calibrated 50 times with fresh noise: the reported sigma of each
  // intrinsic (median over the trials) matches the spread of the estimates (sample standard
  // deviation, ~10 % uncertain with 50 trials) -- including k2 and k3, whose sigma OpenCV 4.6
  // itself under-reports by its SVD pseudo-inverse.
  const CameraModel truth = paperBaslerCamera();
  const ChessboardTexture board(6, 8, 0.020, 0.010);
  const CalibrationPattern pattern = CalibrationPattern::chessboard(6, 8, 0.020);
  const std::vector<Pose> poses = calibrationViewPoses(truth, board.bounds(), 12, {});
  std::vector<cv::Point3f> target_p;
  for (const Eigen::Vector3d& p : board.corners()) target_p.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  std::vector<std::vector<cv::Point2f>> exact;
  for (const Pose& pose : poses) {
    cv::Vec3d rvec, tvec;
    toRvecTvec(pose, rvec, tvec);
    std::vector<cv::Point2f> q;
    cv::projectPoints(target_p, rvec, tvec, truth.cameraMatrix(), truth.distCoeffs(), q);
    exact.push_back(q);
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  const int trials = 50;
  std::vector<std::array<double, 9>> estimates, sigmas;
  for (int t = 0; t < trials; ++t) {
    std::vector<ViewObservation> views(poses.size());
    for (std::size_t v = 0; v < poses.size(); ++v) {
      views[v].name = "view" + std::to_string(v);
      views[v].image_size = cv::Size(truth.width, truth.height);
      views[v].usable = true;
      views[v].object_points = target_p;
      for (const auto& q : exact[v])
        views[v].image_points.emplace_back(float(q.x + noise(rng)), float(q.y + noise(rng)));
    }
    const CameraCalibrationResult r = calibrateCameraFromViews(views, pattern, {});
    const auto& d = r.camera.dist;
    estimates.push_back({r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy, d[0], d[1], d[2], d[3], d[4]});
    sigmas.push_back(r.std_dev);
  }
  const char* names[9] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
  for (std::size_t k = 0; k < 9; ++k) {
    double mean = 0;
    for (const auto& e : estimates) mean += e[k] / trials;
    double var = 0;
    for (const auto& e : estimates) var += (e[k] - mean) * (e[k] - mean) / (trials - 1);
    std::vector<double> s;
    for (const auto& sg : sigmas) s.push_back(sg[k]);
    std::nth_element(s.begin(), s.begin() + trials / 2, s.end());
    const double predicted = s[trials / 2], spread = std::sqrt(var);
    std::cout << names[k] << ": reported sigma " << predicted << ", spread " << spread << "\n";
    EXPECT_GT(spread / predicted, 0.7) << names[k];
    EXPECT_LT(spread / predicted, 1.4) << names[k];
  }
}

TEST(Calibration, RealChessboardMatchesPlainOpenCV) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto files = leftImages(data);
  // Plain OpenCV, as its calibration sample does it.
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::vector<cv::Point3f>> object_points;
  const CalibrationPattern pattern = CalibrationPattern::chessboard(9, 6, 0.025);
  cv::Size size;
  for (const auto& f : files) {
    const cv::Mat gray = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << f;
    size = gray.size();
    std::vector<cv::Point2f> corners;
    ASSERT_TRUE(cv::findChessboardCorners(
        gray, cv::Size(9, 6), corners,
        cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK));
    cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
    image_points.push_back(corners);
    object_points.push_back(pattern.chessboardPoints());
  }
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  CameraCalibrationOptions opt;
  const double rms_cv = cv::calibrateCamera(object_points, image_points, size, K, D, rvecs, tvecs, 0, opt.criteria);

  // Same corner refinement as the sample (fixed 11 px half window): the same calibration.
  opt.detector.adaptive_window = false;
  const auto views = detectPatternInFiles(files, pattern, opt);
  const CameraCalibrationResult r = calibrateCameraFromViews(views, pattern, opt);
  ASSERT_EQ(r.views_used, 13);
  EXPECT_NEAR(r.rms_px, rms_cv, 0.01 * rms_cv);
  EXPECT_NEAR(r.camera.fx, K.at<double>(0, 0), 0.01 * K.at<double>(0, 0));
  EXPECT_NEAR(r.camera.fy, K.at<double>(1, 1), 0.01 * K.at<double>(1, 1));
  EXPECT_NEAR(r.camera.cx, K.at<double>(0, 2), 0.01 * K.at<double>(0, 2));
  EXPECT_NEAR(r.camera.cy, K.at<double>(1, 2), 0.01 * K.at<double>(1, 2));
  std::cout << "left01-14: ours rms " << r.rms_px << " fx " << r.camera.fx << " fy " << r.camera.fy << " cx "
            << r.camera.cx << " cy " << r.camera.cy << " | OpenCV rms " << rms_cv << " fx " << K.at<double>(0, 0)
            << " fy " << K.at<double>(1, 1) << " cx " << K.at<double>(0, 2) << " cy " << K.at<double>(1, 2) << "\n";
  // left02 is the known outlier (OpenCV's published per-view error 1.18 px vs ~0.2 for the others).
  int outliers = 0;
  for (const auto& v : r.views) {
    if (v.outlier) {
      ++outliers;
      EXPECT_NE(v.name.find("left02"), std::string::npos) << v.name;
    }
  }
  EXPECT_EQ(outliers, 1);

  // The default detector clamps the window to the corner spacing: a much smaller residual.
  opt.detector.adaptive_window = true;
  const CameraCalibrationResult a = calibrateCameraFromViews(detectPatternInFiles(files, pattern, opt), pattern, opt);
  std::cout << "left01-14 with the adaptive window: rms " << a.rms_px << " fx " << a.camera.fx << " fy " << a.camera.fy
            << " cx " << a.camera.cx << " cy " << a.camera.cy << "\n";
  EXPECT_LT(a.rms_px, 0.6 * rms_cv);
  EXPECT_NEAR(a.camera.fx, K.at<double>(0, 0), 0.01 * K.at<double>(0, 0));
}

TEST(Calibration, RealChessboardMatchesPublishedReference) {
  // OpenCV's left_intrinsics.yml: flags FIX_ASPECT_RATIO, fx = fy = 535.9157, cx 342.2832,
  // cy 235.5708, RMS 0.39259 (SOURCE.md: expect about +-2 px and RMS 0.35-0.45 across versions).
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const CalibrationPattern pattern = CalibrationPattern::chessboard(9, 6, 0.025);
  CameraCalibrationOptions opt;
  opt.flags = cv::CALIB_FIX_ASPECT_RATIO;
  opt.detector.adaptive_window = false;  // the reference was made with the sample's 11 px window
  const auto r = calibrateCameraFromViews(detectPatternInFiles(leftImages(data), pattern, opt), pattern, opt);
  EXPECT_NEAR(r.camera.fx, 535.9157, 2.0);
  EXPECT_NEAR(r.camera.fy, 535.9157, 2.0);
  EXPECT_NEAR(r.camera.cx, 342.2832, 2.0);
  EXPECT_NEAR(r.camera.cy, 235.5708, 2.0);
  EXPECT_GT(r.rms_px, 0.35);
  EXPECT_LT(r.rms_px, 0.45);
  EXPECT_GT(r.std_dev[1], 0);
  EXPECT_LT(r.std_dev[1], 5);
}

TEST(Calibration, RealCharucoMatchesTutorialCalibration) {
  // 4 photos of a 5x7 ChArUco board (square 0.04, marker 0.02, DICT_6X6_250); OpenCV's published
  // result from exactly these images: fx 452.51, fy 456.77, cx 317.70, cy 277.75, RMS 0.1823. With 4
  // views f moves ~1 % between OpenCV versions (SOURCE.md): f +-1.5 %, c +-5 px, RMS +-0.03 px.
  ARMCAL_REQUIRE_SHARED_DATA(data);
  std::vector<fs::path> files;
  for (int i = 0; i < 4; ++i) files.push_back(data / "charuco-calibration" / ("img_0" + std::to_string(i) + ".jpg"));
  const CalibrationPattern pattern =
      CalibrationPattern::charuco(5, 7, 0.04, 0.02, loadDictionary("DICT_6X6_250"), "DICT_6X6_250");
  CameraCalibrationOptions opt;
  const auto views = detectPatternInFiles(files, pattern, opt);
  const auto r = calibrateCameraFromViews(views, pattern, opt);
  ASSERT_EQ(r.views_used, 4);
  cv::FileStorage fs((data / "charuco-calibration" / "tutorial_camera_charuco.yml").string(), cv::FileStorage::READ);
  cv::Mat K;
  double ref_rms = 0;
  fs["camera_matrix"] >> K;
  fs["avg_reprojection_error"] >> ref_rms;
  ASSERT_FALSE(K.empty());
  EXPECT_NEAR(r.camera.fx, K.at<double>(0, 0), 0.015 * K.at<double>(0, 0));
  EXPECT_NEAR(r.camera.fy, K.at<double>(1, 1), 0.015 * K.at<double>(1, 1));
  EXPECT_NEAR(r.camera.cx, K.at<double>(0, 2), 5.0);
  EXPECT_NEAR(r.camera.cy, K.at<double>(1, 2), 5.0);
  EXPECT_NEAR(r.rms_px, ref_rms, 0.03);
  std::cout << "charuco: fx " << r.camera.fx << " fy " << r.camera.fy << " cx " << r.camera.cx << " cy " << r.camera.cy
            << " rms " << r.rms_px << " (reference " << K.at<double>(0, 0) << " " << K.at<double>(1, 1) << " "
            << K.at<double>(0, 2) << " " << K.at<double>(1, 2) << " " << ref_rms << ")\n";
}

TEST(Calibration, RejectsTooFewViewsAndBadPatterns) {
  const cv::Mat blank(120, 160, CV_8UC1, cv::Scalar(128));
  const CalibrationPattern pattern = CalibrationPattern::chessboard(6, 8, 0.02);
  std::vector<ViewObservation> views;
  for (int i = 0; i < 4; ++i) views.push_back(detectPattern(blank, "blank" + std::to_string(i), pattern, {}));
  for (const auto& v : views) {
    EXPECT_FALSE(v.usable);
    EXPECT_NE(v.rejection.find("not found"), std::string::npos);
  }
  try {
    calibrateCameraFromViews(views, pattern, {});
    FAIL() << "expected NotFoundError";
  } catch (const NotFoundError& e) {
    EXPECT_NE(std::string(e.what()).find("blank2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CalibrationPattern::chessboard(6, 8, 0.0).validate(), InputError);
  EXPECT_THROW(CalibrationPattern::chessboard(6, 8, -0.02).validate(), InputError);
  EXPECT_THROW(CalibrationPattern::chessboard(1, 8, 0.02).validate(), InputError);
  EXPECT_THROW(CalibrationPattern::charuco(5, 7, 0.04, 0.05, loadDictionary("DICT_6X6_250"), "d").validate(),
               InputError);
  CameraCalibrationOptions rational;
  rational.flags = cv::CALIB_RATIONAL_MODEL;
  EXPECT_THROW(calibrateCameraFromViews(views, pattern, rational), InputError);
}

TEST(ImageFile, ErrorsNameTheFileAndTheProblem) {
  const fs::path dir = test::scratchDir("images");
  auto expectError = [](const fs::path& p, const std::string& what) {
    try {
      readGrayImage(p);
      FAIL() << "expected InputError for " << p;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(p.string()), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  expectError(dir / "missing.png", "no such file");
  cv::Mat img(40, 50, CV_8UC1, cv::Scalar(90));
  cv::circle(img, {25, 20}, 10, cv::Scalar(200), -1);
  writeImage(dir / "ok.png", img, Overwrite::kRefuse);
  writeImage(dir / "ok.jpg", img, Overwrite::kRefuse);
  EXPECT_EQ(cv::norm(readGrayImage(dir / "ok.png"), img, cv::NORM_INF), 0);
  for (const char* ext : {"png", "jpg"}) {
    std::ifstream in(dir / (std::string("ok.") + ext), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const fs::path cut = dir / (std::string("cut.") + ext);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
    expectError(cut, "truncated");
  }
  std::ofstream(dir / "text.png") << "not an image at all";
  expectError(dir / "text.png", "not a readable image");
  std::ofstream(dir / "empty.png").close();
  expectError(dir / "empty.png", "empty file");
  expectError(dir, "not a regular file");
  EXPECT_THROW(writeImage(dir / "ok.png", img, Overwrite::kRefuse), InputError);
}

TEST(Undistort, StraightensRenderedDistortion) {
  // A camera with distortion; undistorting the projection of a point must land where the
  // distortion-free camera (same K) projects it.
  CameraModel cam;
  cam.width = 320;
  cam.height = 240;
  cam.fx = cam.fy = 300;
  cam.cx = 160;
  cam.cy = 120;
  cam.dist = {-0.3, 0.1, 0.001, -0.001, 0};
  const Undistorter u(cam);
  cv::Mat img(240, 320, CV_8UC1, cv::Scalar(0));
  const Eigen::Vector3d cam_p(0.25, -0.18, 1.0);
  const Eigen::Vector2d q = cam.project(cam_p);
  cv::circle(img, cv::Point(cvRound(q.x() * 16), cvRound(q.y() * 16)), 3 * 16, cv::Scalar(255), -1, cv::LINE_AA, 4);
  const cv::Mat out = u.apply(img);
  const cv::Moments m = cv::moments(out);
  const Eigen::Vector2d expected(cam.fx * 0.25 + cam.cx, cam.fy * -0.18 + cam.cy);
  EXPECT_NEAR(m.m10 / m.m00, expected.x(), 0.3);
  EXPECT_NEAR(m.m01 / m.m00, expected.y(), 0.3);
  EXPECT_EQ(u.outputCamera().dist[0], 0);
  EXPECT_THROW(Undistorter(cam, 1.5), InputError);
  EXPECT_THROW(u.apply(cv::Mat(10, 10, CV_8UC1)), InputError);
}
