// The calibrate / undistort / render commands run as a user runs them, including bad input: each
// failure must exit non-zero with a message naming the file and the problem, and leave no output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "armcal/camera/calibration.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/report/calibration_report.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string output;  // stdout + stderr
};

CliRun runArmcal(const std::string& args) {
  // One log per test process: ctest runs the TESTs of this file in parallel processes.
  const fs::path log =
      fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / ("cli_calibrate_" + std::to_string(::getpid()) + ".log");
  fs::create_directories(log.parent_path());
  const std::string cmd = std::string(ARMCAL_EXE) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  return r;
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// A small camera so that renders are quick: 640x480, mild barrel distortion.
fs::path smallCamera(const fs::path& dir) {
  armcal::CameraModel cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = cam.fy = 600;
  cam.cx = 319.5;
  cam.cy = 239.5;
  cam.dist = {-0.12, 0.05, 0.0005, -0.0003, 0};
  const fs::path p = dir / "small_camera.yaml";
  armcal::saveCamera(p, cam, {}, armcal::Overwrite::kAllow);
  return p;
}

std::string views(const fs::path& dir, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "view_%03d.png", i);
    s += " " + (dir / b).string();
  }
  return s;
}

const char* kBoard = " --pattern chessboard --cols 9 --rows 6 --square 0.025";

class CliCalibrate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = armcal::test::scratchDir("cli");
    camera_ = smallCamera(dir_);
    const CliRun r =
        runArmcal("render --camera " + camera_.string() +
                  " --cols 9 --rows 6 --square 0.025 --random 8 --distance 0.5 0.8 --blur 0.8 --noise 1 -o " +
                  (dir_ / "views").string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  fs::path dir_, camera_;
};

}  // namespace

TEST_F(CliCalibrate, CalibratesRenderedViewsAndRefusesToOverwrite) {
  const fs::path out = dir_ / "camera.yaml", json = dir_ / "report.json";
  const std::string args =
      std::string("calibrate") + kBoard + " -o " + out.string() + " --json " + json.string() + views(dir_ / "views", 8);
  CliRun r = runArmcal(args);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "RMS reprojection error")) << r.output;
  EXPECT_TRUE(contains(r.output, "std_dev")) << r.output;
  armcal::CameraFileInfo info;
  const armcal::CameraModel cam = armcal::loadCamera(out, &info);
  EXPECT_NEAR(cam.fx, 600, 3);
  EXPECT_NEAR(cam.cx, 319.5, 3);
  ASSERT_TRUE(info.avg_reprojection_error.has_value());
  EXPECT_LT(*info.avg_reprojection_error, 0.1);
  const auto doc = armcal::readJsonDocument(json, "armcal.calibration_report", armcal::kCalibrationReportFormatVersion);
  EXPECT_EQ(doc["views"].size(), 8u);
  EXPECT_TRUE(doc["std_dev"].contains("k3"));
  EXPECT_FALSE(doc.contains("truth"));
  // Every used view's corners and residuals: as many as its corners, and their RMS is the view's.
  const armcal::CalibrationReportFile back = armcal::readCalibrationReport(json);
  EXPECT_EQ(back.result.rms_px, doc["rms_px"].get<double>());
  for (const armcal::ViewReport& v : back.result.views) {
    ASSERT_TRUE(v.used) << v.name;
    ASSERT_EQ(v.corners_px.size(), static_cast<std::size_t>(v.corners)) << v.name;
    ASSERT_EQ(v.residuals_px.size(), v.corners_px.size()) << v.name;
    double sum2 = 0;
    for (const auto& e : v.residuals_px) sum2 += e.squaredNorm();
    EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(v.residuals_px.size())), v.rms_px, 1e-4) << v.name;
  }
  // The truth files beside the renders agree with the pixel convention and the camera.
  const auto truth = armcal::readJsonDocument(dir_ / "views" / "view_000.json", "armcal.render_truth", 2);
  EXPECT_EQ(truth["points"].size(), 54u);

  r = runArmcal(args);  // outputs exist now
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, out.string())) << r.output;
  EXPECT_TRUE(contains(r.output, "--force")) << r.output;
  r = runArmcal(args + " --force");
  EXPECT_EQ(r.code, 0) << r.output;
  // --truth: the true camera's values and the errors in the intrinsics table and the report.
  fs::copy_file(out, dir_ / "truth.yaml", fs::copy_options::overwrite_existing);
  r = runArmcal(args + " --force --truth " + (dir_ / "truth.yaml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "error_in_sigma")) << r.output;
  const auto with_truth =
      armcal::readJsonDocument(json, "armcal.calibration_report", armcal::kCalibrationReportFormatVersion);
  ASSERT_TRUE(with_truth.contains("truth"));
  EXPECT_EQ(with_truth["truth"]["fx"].get<double>(), cam.fx);
  ASSERT_TRUE(armcal::readCalibrationReport(json).truth.has_value());
  EXPECT_EQ(armcal::readCalibrationReport(json).truth->cy, cam.cy);
  r = runArmcal(args + " --force --truth " + (dir_ / "missing.yaml").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "missing.yaml")) << r.output;

  // undistort the views with the result
  r = runArmcal("undistort --camera " + out.string() + " -o " + (dir_ / "undist").string() + views(dir_ / "views", 2));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "undist" / "view_001.png"));
  r = runArmcal("undistort --camera " + out.string() + " -o " + (dir_ / "undist").string() + views(dir_ / "views", 2));
  EXPECT_EQ(r.code, 2) << r.output;  // refuses to overwrite
  r = runArmcal("undistort --camera " + out.string() + " --alpha 3 -o " + (dir_ / "undist2").string() +
                views(dir_ / "views", 1));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--alpha")) << r.output;
}

// undistort keeps the channels and depth: a colour image comes out in colour, each channel exactly
// what undistorting that channel alone as a grey image gives; a 16-bit image stays 16-bit; and
// --output-camera writes the distortion-free camera of the outputs (the K it prints).
TEST_F(CliCalibrate, UndistortKeepsChannelsAndWritesTheOutputCamera) {
  const cv::Mat grey = cv::imread((dir_ / "views" / "view_000.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(grey.empty());
  cv::Mat ramp(grey.size(), CV_8UC1);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<uchar>(y, x) = static_cast<uchar>((x + 2 * y) % 256);
  cv::Mat colour, deep;
  cv::merge(std::vector<cv::Mat>{grey, ramp, 255 - grey}, colour);
  grey.convertTo(deep, CV_16U, 257.0);
  fs::create_directories(dir_ / "in");
  ASSERT_TRUE(cv::imwrite((dir_ / "in" / "colour.png").string(), colour));
  ASSERT_TRUE(cv::imwrite((dir_ / "in" / "deep.png").string(), deep));
  std::vector<std::string> channel_files;
  for (int c = 0; c < 3; ++c) {
    cv::Mat ch;
    cv::extractChannel(colour, ch, c);
    channel_files.push_back((dir_ / "in" / ("ch" + std::to_string(c) + ".png")).string());
    ASSERT_TRUE(cv::imwrite(channel_files.back(), ch));
  }
  const std::string cam = camera_.string(), out = (dir_ / "und").string();
  CliRun r =
      runArmcal("undistort --camera " + cam + " --alpha 0.5 --output-camera " + (dir_ / "pinhole.yaml").string() +
                " -o " + out + " " + (dir_ / "in" / "colour.png").string() + " " + (dir_ / "in" / "deep.png").string() +
                " " + channel_files[0] + " " + channel_files[1] + " " + channel_files[2]);
  ASSERT_EQ(r.code, 0) << r.output;
  const cv::Mat uc = cv::imread(out + "/colour.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(uc.type(), CV_8UC3);
  for (int c = 0; c < 3; ++c) {
    cv::Mat got, want = cv::imread(out + "/ch" + std::to_string(c) + ".png", cv::IMREAD_UNCHANGED);
    cv::extractChannel(uc, got, c);
    ASSERT_EQ(want.type(), CV_8UC1);
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0) << "channel " << c;
  }
  EXPECT_EQ(cv::imread(out + "/deep.png", cv::IMREAD_UNCHANGED).type(), CV_16UC1);
  const armcal::CameraModel pin = armcal::loadCamera(dir_ / "pinhole.yaml");
  for (double d : pin.dist) EXPECT_EQ(d, 0.0);
  std::ostringstream k;
  k << "fx " << pin.fx << "  fy " << pin.fy;
  EXPECT_TRUE(contains(r.output, k.str())) << r.output << " vs " << k.str();
  EXPECT_NE(pin.fx, 600.0) << "--alpha 0.5 gives a new K";
  // The camera output is checked with the others: an existing one is refused before any image.
  r = runArmcal("undistort --camera " + cam + " --output-camera " + (dir_ / "pinhole.yaml").string() + " -o " +
                (dir_ / "und2").string() + " " + (dir_ / "in" / "colour.png").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "und2" / "colour.png"));
  r = runArmcal("undistort --camera " + cam + " --output-camera " + cam + " --force -o " + (dir_ / "und3").string() +
                " " + (dir_ / "in" / "colour.png").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(armcal::loadCamera(camera_).fx, 600.0) << "the input camera is never replaced";
  // The camera may go into the output folder that the command creates (README: -o undistorted/
  // --output-camera undistorted/camera.yaml), but not onto one of the images it writes there.
  r = runArmcal("undistort --camera " + cam + " --output-camera " + (dir_ / "und4" / "camera.yaml").string() + " -o " +
                (dir_ / "und4").string() + " " + (dir_ / "in" / "colour.png").string());
  EXPECT_EQ(r.code, 0) << r.output;
  const armcal::CameraModel inside = armcal::loadCamera(dir_ / "und4" / "camera.yaml");
  for (double d : inside.dist) EXPECT_EQ(d, 0.0);
  std::ostringstream k4;
  k4 << "fx " << inside.fx << "  fy " << inside.fy;
  EXPECT_TRUE(contains(r.output, k4.str())) << r.output << " vs " << k4.str();
  EXPECT_TRUE(fs::exists(dir_ / "und4" / "colour.png"));
  r = runArmcal("undistort --camera " + cam + " --output-camera " + (dir_ / "und5" / "colour.png").string() + " -o " +
                (dir_ / "und5").string() + " " + (dir_ / "in" / "colour.png").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "two outputs on one path")) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "und5" / "colour.png"));
}

// OpenCV's left01-14 (left10 has no full board): `--subpix-window 11` refines as OpenCV's sample
// does (a fixed 11 px half window) and gives exactly the library's calibration with that window;
// the default adaptive window gives the library's default one, and the two differ visibly (the
// figure the user wants to reproduce is OpenCV's published fx ≈ 536).
TEST(CliCalibrateRealData, SubpixWindowReproducesOpenCVsSample) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  std::vector<fs::path> files;
  std::string list;
  for (const char* n : {"01", "02", "03", "04", "05", "06", "07", "08", "09", "11", "12", "13", "14"}) {
    files.push_back(data / "chessboard-left" / (std::string("left") + n + ".jpg"));
    list += " " + files.back().string();
  }
  const fs::path dir = armcal::test::scratchDir("cli_subpix");
  const std::string base = " --pattern chessboard --cols 9 --rows 6 --square 0.025 --force";
  CliRun r = runArmcal("calibrate" + base + " --subpix-window 11 -o " + (dir / "fixed.yaml").string() + list);
  ASSERT_EQ(r.code, 0) << r.output;
  r = runArmcal("calibrate" + base + " -o " + (dir / "adaptive.yaml").string() + list);
  ASSERT_EQ(r.code, 0) << r.output;
  const armcal::CalibrationPattern pattern = armcal::CalibrationPattern::chessboard(9, 6, 0.025);
  armcal::CameraCalibrationOptions opt;
  opt.detector.adaptive_window = false;
  opt.detector.subpix_half_window = 11;
  const auto fixed = armcal::calibrateCameraFromViews(armcal::detectPatternInFiles(files, pattern, opt), pattern, opt);
  opt.detector = armcal::ChessboardDetectorOptions{};
  const auto adaptive =
      armcal::calibrateCameraFromViews(armcal::detectPatternInFiles(files, pattern, opt), pattern, opt);
  const armcal::CameraModel cf = armcal::loadCamera(dir / "fixed.yaml"), ca = armcal::loadCamera(dir / "adaptive.yaml");
  EXPECT_EQ(cf.fx, fixed.camera.fx);
  EXPECT_EQ(cf.fy, fixed.camera.fy);
  EXPECT_EQ(ca.fx, adaptive.camera.fx);
  EXPECT_NEAR(cf.fx, 536.1, 2.0) << "OpenCV's sample on these images";
  EXPECT_GT(std::abs(cf.fx - ca.fx), 1.0) << "the window matters on these images";
  r = runArmcal("calibrate" + base + " --subpix-window -3 -o " + (dir / "bad.yaml").string() + list);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "--subpix-window")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad.yaml"));
}

// A square of "5" is 5 mm typed as metres: it still calibrates (the intrinsics do not depend on the
// scale), but says so (above 10 m it is refused outright); 0.025 says nothing.
TEST_F(CliCalibrate, SquareThatLooksLikeMillimetresIsWarnedAbout) {
  const std::string rest = " --pattern chessboard --cols 9 --rows 6 -o " + (dir_ / "mm.yaml").string() + " --force" +
                           views(dir_ / "views", 4);
  CliRun r = runArmcal("calibrate --square 5" + rest);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: --square 5 means 5 metres")) << r.output;
  EXPECT_TRUE(contains(r.output, "5 mm would be 0.005")) << r.output;
  r = runArmcal("calibrate --square 25" + rest);
  EXPECT_EQ(r.code, 2) << r.output;
  r = runArmcal("calibrate --square 0.025" + rest);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "warning: --square")) << r.output;
}

TEST_F(CliCalibrate, BadImagesNameTheFile) {
  const fs::path out = dir_ / "camera.yaml";
  const std::string base = std::string("calibrate") + kBoard + " -o " + out.string() + views(dir_ / "views", 6);
  // missing
  CliRun r = runArmcal(base + " " + (dir_ / "nope.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, (dir_ / "nope.png").string() + ": no such file")) << r.output;
  // unreadable (not an image)
  std::ofstream(dir_ / "text.png") << "hello";
  r = runArmcal(base + " " + (dir_ / "text.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, (dir_ / "text.png").string() + ": not a readable image")) << r.output;
  // truncated
  {
    std::ifstream in(dir_ / "views" / "view_007.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir_ / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  r = runArmcal(base + " " + (dir_ / "cut.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, (dir_ / "cut.png").string() + ": truncated PNG")) << r.output;
  // a different size
  ASSERT_EQ(runArmcal("render --preset paper --random 1 -o " + (dir_ / "big").string()).code, 0);
  r = runArmcal(base + " " + (dir_ / "big" / "view_000.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, (dir_ / "big" / "view_000.png").string() + ": image is 2430x1984")) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "no output may be written when the job fails";
}

TEST_F(CliCalibrate, PatternNotFoundIsSkippedAndTooFewViewsFail) {
  const fs::path out = dir_ / "camera.yaml";
  // A view of the wrong board: skipped and listed, the calibration still succeeds.
  CliRun r = runArmcal("render --camera " + camera_.string() + " --cols 5 --rows 4 --square 0.03 --random 1 -o " +
                       (dir_ / "other").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string other = (dir_ / "other" / "view_000.png").string();
  r = runArmcal(std::string("calibrate") + kBoard + " -o " + out.string() + views(dir_ / "views", 5) + " " + other);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, other)) << r.output;
  EXPECT_TRUE(contains(r.output, "not found")) << r.output;
  fs::remove(out);
  // Only 2 usable views: error (exit 3), listing the rejected one, nothing written.
  r = runArmcal(std::string("calibrate") + kBoard + " -o " + out.string() + views(dir_ / "views", 2) + " " + other);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "only 2 usable view")) << r.output;
  EXPECT_TRUE(contains(r.output, other)) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliCalibrate, BadSizesAndUnwritableOutput) {
  const fs::path out = dir_ / "camera.yaml";
  for (const char* sq : {"0", "-0.02"}) {
    const CliRun r = runArmcal(std::string("calibrate --pattern chessboard --cols 9 --rows 6 --square ") + sq + " -o " +
                               out.string() + views(dir_ / "views", 3));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, "--square")) << r.output;
  }
  CliRun r =
      runArmcal(std::string("calibrate") + kBoard + " -o /nonexistent-dir/camera.yaml" + views(dir_ / "views", 3));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "/nonexistent-dir/camera.yaml")) << r.output;
  r = runArmcal(std::string("calibrate --pattern charuco --squares-x 5 --squares-y 7 --square 0.04 --marker 0.05 -o ") +
                out.string() + views(dir_ / "views", 3));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--marker")) << r.output;
  r = runArmcal("render --pose 1,2,3 -o " + (dir_ / "x").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "expected 6 numbers")) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliCalibrateReal, ChessboardPhotos) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const fs::path dir = armcal::test::scratchDir("real");
  std::string files;
  for (const char* n : {"01", "02", "03", "04", "05", "06", "07", "08", "09", "11", "12", "13", "14"}) {
    files += " " + (data / "chessboard-left" / (std::string("left") + n + ".jpg")).string();
  }
  const CliRun r = runArmcal(std::string("calibrate") + kBoard + " -o " + (dir / "left.yaml").string() + files);
  ASSERT_EQ(r.code, 0) << r.output;
  const armcal::CameraModel cam = armcal::loadCamera(dir / "left.yaml");
  EXPECT_NEAR(cam.fx, 536, 6);
  EXPECT_NEAR(cam.cx, 342, 3);
}

// A fisheye lens through the CLI as a user meets it: a ROS camera_info with distortion_model
// equidistant (read as plumb_bob before — a wrong camera with exit 0), renders through it,
// `calibrate --model fisheye`, the camera file read back by undistort and exported to ROS again; an
// OpenCV tutorial file without image size needs --image-size; unknown models are refused.
TEST(CliCalibrateLens, FisheyeFromRosCameraInfoToCalibrationAndBack) {
  const fs::path dir = armcal::test::scratchDir("cli_fisheye");
  const fs::path ros = dir / "fisheye_camera_info.yaml";
  std::ofstream(ros) << "image_width: 640\nimage_height: 480\ncamera_name: fish\n"
                        "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [306.1, 0, 319.4, 0, 306.4, 240.2, 0, 0, 1]\n"
                        "distortion_model: equidistant\n"
                        "distortion_coefficients:\n  rows: 1\n  cols: 4\n  data: [-0.021, 0.0043, -0.0021, 0.00031]\n";
  CliRun r = runArmcal("camera " + ros.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "lens model   fisheye")) << r.output;
  const armcal::CameraModel truth = armcal::loadCamera(ros);
  ASSERT_EQ(truth.lens, armcal::LensModel::kFisheye);
  r = runArmcal("render --camera " + ros.string() +
                " --cols 9 --rows 6 --square 0.025 --random 12 --distance 0.3 0.45 --blur 0.8 --noise 1 -o " +
                (dir / "views").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path out = dir / "camera.yaml";
  r = runArmcal(std::string("calibrate") + kBoard + " --model fisheye -o " + out.string() + views(dir / "views", 12));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "k4")) << r.output;
  const armcal::CameraModel cam = armcal::loadCamera(out);
  EXPECT_EQ(cam.lens, armcal::LensModel::kFisheye);
  EXPECT_NEAR(cam.fx / truth.fx, 1, 2e-3);
  EXPECT_NEAR(cam.cx, truth.cx, 1);
  EXPECT_TRUE(contains(armcal::test::readFile(out), "distortion_model: fisheye")) << armcal::test::readFile(out);
  r = runArmcal("undistort --camera " + out.string() + " -o " + (dir / "undist").string() + views(dir / "views", 1));
  EXPECT_EQ(r.code, 0) << r.output;
  r = runArmcal("camera " + out.string() + " --ros " + (dir / "back_ros.yaml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(armcal::test::readFile(dir / "back_ros.yaml"), "distortion_model: equidistant"));
  EXPECT_EQ(armcal::loadCamera(dir / "back_ros.yaml").lens, armcal::LensModel::kFisheye);

  r = runArmcal(std::string("calibrate") + kBoard + " --model kannala -o " + (dir / "x.yaml").string() +
                views(dir / "views", 3));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--model: expected brown, rational, rational+prism or fisheye")) << r.output;
  const fs::path bad = dir / "bad_camera_info.yaml";
  std::ofstream(bad) << "image_width: 640\nimage_height: 480\n"
                        "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [306.1, 0, 319.4, 0, 306.4, 240.2, 0, 0, 1]\n"
                        "distortion_model: double_sphere\n"
                        "distortion_coefficients:\n  rows: 1\n  cols: 4\n  data: [0, 0, 0, 0]\n";
  r = runArmcal("camera " + bad.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, bad.string())) << r.output;
  EXPECT_TRUE(contains(r.output, "'double_sphere' is not supported")) << r.output;

  const fs::path tutorial = dir / "tutorial.yml";
  std::ofstream(tutorial) << "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                             "   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
                             "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                             "   data: [ -0.1, 0.01, 0., 0., 0. ]\n";
  r = runArmcal("camera " + tutorial.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--image-size WxH")) << r.output;
  r = runArmcal("camera " + tutorial.string() + " --image-size 640x480");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "640 x 480")) << r.output;
  r = runArmcal("camera " + tutorial.string() + " --image-size 640by480");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--image-size: expected WxH")) << r.output;
}

// `render --pattern charuco` and `--pattern map` make the inputs of calibrate and detect with exact
// truth: calibrating the ChArUco renders recovers the camera that rendered them, and the marker
// corners detect finds in the map renders are where the truth files put them (id = marker id·4 +
// corner). Options of another pattern, and a map without --map, are refused before any output.
TEST_F(CliCalibrate, RendersCharucoAndMapWithTruthThatDetectionConfirms) {
  const std::string cam = camera_.string();
  CliRun r = runArmcal("render --camera " + cam +
                       " --pattern charuco --squares-x 5 --squares-y 7 --square 0.03 "
                       "--marker 0.022 --random 10 --distance 0.45 0.7 --blur 0.8 --noise 1 -o " +
                       (dir_ / "charuco").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto ct = armcal::readJsonDocument(dir_ / "charuco" / "view_000.json", "armcal.render_truth", 2);
  EXPECT_EQ(ct["target"]["kind"], "charuco");
  EXPECT_EQ(ct["points"].size(), 24u);  // (5-1) x (7-1) ChArUco corners
  r = runArmcal(
      "calibrate --pattern charuco --squares-x 5 --squares-y 7 --square 0.03 --marker 0.022 "
      "--dictionary DICT_6X6_250 -o " +
      (dir_ / "charuco.yaml").string() + views(dir_ / "charuco", 10));
  ASSERT_EQ(r.code, 0) << r.output;
  const armcal::CameraModel got = armcal::loadCamera(dir_ / "charuco.yaml");
  EXPECT_NEAR(got.fx, 600, 600 * 0.003) << r.output;
  EXPECT_NEAR(got.fy, 600, 600 * 0.003);
  EXPECT_NEAR(got.cx, 319.5, 1.5);
  EXPECT_NEAR(got.cy, 239.5, 1.5);
  EXPECT_NEAR(got.dist[0], -0.12, 0.01);

  r = runArmcal("render --camera " + cam +
                " --pattern map --map paper_a --random 3 --distance 0.55 0.75 --blur 0.8 "
                "--noise 1 -o " +
                (dir_ / "shots").string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = runArmcal("detect --camera " + cam + " --map paper_a --json " + (dir_ / "det.json").string() +
                views(dir_ / "shots", 3));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto det = armcal::readJsonDocument(dir_ / "det.json", "armcal.detections", 1);
  int compared = 0;
  double worst = 0;
  for (int v = 0; v < 3; ++v) {
    char name[32];
    std::snprintf(name, sizeof name, "view_%03d.json", v);
    const auto truth = armcal::readJsonDocument(dir_ / "shots" / name, "armcal.render_truth", 2);
    ASSERT_EQ(truth["target"]["kind"], "marker_map");
    ASSERT_EQ(truth["points"].size(), 24u);
    for (const auto& m : det["images"][v]["markers"]) {
      for (int k = 0; k < 4; ++k) {
        for (const auto& p : truth["points"]) {
          if (p["id"].get<int>() != m["id"].get<int>() * 4 + k) continue;
          ASSERT_TRUE(p["visible"].get<bool>());
          const double du = m["corners_px"][k][0].get<double>() - p["q_px"][0].get<double>();
          const double dv = m["corners_px"][k][1].get<double>() - p["q_px"][1].get<double>();
          worst = std::max(worst, std::hypot(du, dv));
          ++compared;
        }
      }
    }
  }
  EXPECT_GE(compared, 3 * 20) << "most markers of every view detected";
  EXPECT_LT(worst, 0.15) << "detected corners are where the truth puts them";

  r = runArmcal("render --camera " + cam + " --pattern map --cols 5 --map paper_a --random 1 -o " +
                (dir_ / "bad1").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--cols: applies to --pattern chessboard")) << r.output;
  r = runArmcal("render --camera " + cam + " --map paper_a --random 1 -o " + (dir_ / "bad2").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--map: applies to --pattern map")) << r.output;
  r = runArmcal("render --camera " + cam + " --pattern map --random 1 -o " + (dir_ / "bad3").string());
  EXPECT_EQ(r.code, 2) << r.output;
  r = runArmcal("render --camera " + cam +
                " --pattern charuco --squares-x 5 --squares-y 7 --square 0.03 --marker 0.04 "
                "--random 1 -o " +
                (dir_ / "bad4").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--marker")) << r.output;
  for (const char* d : {"bad1", "bad2", "bad3", "bad4"}) EXPECT_FALSE(fs::exists(dir_ / d / "view_000.png")) << d;
}
