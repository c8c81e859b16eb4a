// Issue 11, tried as a hostile and careless user would: every case listed there runs here as the
// user ran it. Bad input must exit 2 with the option/file named and no raw OpenCV/std text; no input
// is ever replaced; a failed command leaves none of its outputs; SIGTERM is handled like SIGINT.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "armcal/calibration/simulation.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/markers/marker_map.hpp"
#include "estimation/estimation_study.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;  // stdout + stderr
};

/// Runs armcal in `dir` through the shell; `prefix` goes before it (ulimit, timeout, ...) and
/// applies to armcal only: its output goes through a pipe to a log beside `dir`, so that a file-size
/// limit never cuts what it printed.
Result armcal(const std::string& args, const fs::path& dir, const std::string& prefix = "") {
  const fs::path log = dir.string() + ".log", code = dir.string() + ".code";
  const std::string cmd = "cd '" + dir.string() + "' && { " + prefix + " '" + ARMCAL_EXE + "' " + args +
                          "; echo $? > '" + code.string() + "'; } 2>&1 | cat > '" + log.string() + "'";
  std::system(cmd.c_str());
  Result r;
  const std::string c = test::readFile(code);
  r.code = c.empty() ? -1 : std::stoi(c);
  r.out = test::readFile(log);
  fs::remove(log);
  fs::remove(code);
  return r;
}

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

/// No text of OpenCV, the standard library, yaml-cpp or nlohmann-json in what the user saw.
void expectNoInternals(const std::string& out) {
  for (const char* raw :
       {"OpenCV(", "error: (-", "Assertion failed", "std::", "bad_alloc", "basic_filebuf", "filesystem error",
        "[json.exception", "yaml-cpp", "terminate called", "libpng", "Corrupt JPEG", "A subcommand is required"}) {
    EXPECT_FALSE(has(out, raw)) << "raw '" << raw << "' reached the user:\n" << out;
  }
}

/// Files in `dir` other than `keep` (hidden temporaries included).
std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + " ";
  return s;
}

// A 640x480 camera file; `matrix` replaces the camera_matrix data, `width` the image_width.
fs::path writeCamera(const fs::path& p, const std::string& matrix = "600, 0, 319.5, 0, 600, 239.5, 0, 0, 1",
                     const std::string& width = "640") {
  std::ofstream(p) << "%YAML:1.0\n---\nimage_width: " << width
                   << "\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                      "   data: [ "
                   << matrix
                   << " ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                      "   data: [ 0, 0, 0, 0, 0 ]\n";
  return p;
}

// ---------------------------------------------------------------------------------------------
// Options: every numeric option checked at entry (crashes and silent wrong results of the issue).

TEST(Hostile, IdentifyPixelSigmaZeroNanInfTinyNegativeAreRefused) {
  const fs::path dir = test::scratchDir("h");
  for (const char* v : {"0", "nan", "inf", "1e-300", "-1"}) {
    const Result r = armcal(std::string("identify nowhere -o out --pixel-sigma ") + v, dir);
    EXPECT_EQ(r.code, 2) << v << ": " << r.out;
    EXPECT_TRUE(has(r.out, "--pixel-sigma: expected a finite number >= 0.001 and <= 100 [px]")) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(Hostile, IdentifyJointSigmaAndFoldsAreChecked) {
  const fs::path dir = test::scratchDir("h");
  for (const char* v : {"-1", "nan"}) {
    const Result r = armcal(std::string("identify nowhere -o out --joint-sigma-deg ") + v, dir);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_TRUE(has(r.out, "--joint-sigma-deg: expected a finite number >= 0 and <= 90 [deg]")) << r.out;
  }
  const Result f = armcal("identify nowhere -o out --folds -1", dir);
  EXPECT_EQ(f.code, 2) << f.out;
  EXPECT_TRUE(has(f.out, "--folds: expected a whole number >= 0")) << f.out;
}

TEST(Hostile, PlanPosesPixelSigmaZeroIsRefused) {
  const fs::path dir = test::scratchDir("h");
  const Result r =
      armcal("plan-poses --camera-preset paper --map-preset paper_a --poses 5 --pixel-sigma 0 -o p.csv", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "--pixel-sigma: expected")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "p.csv"));
}

TEST(Hostile, RenderPoseNanAndHugeBlurAreRefused) {
  const fs::path dir = test::scratchDir("h");
  const Result p = armcal("render --pose nan,0,0,0,0,0.5 -o views", dir);
  EXPECT_EQ(p.code, 2) << p.out;
  EXPECT_TRUE(has(p.out, "--pose")) << p.out;
  EXPECT_FALSE(fs::exists(dir / "views" / "view_000.json"));
  const Result b = armcal("render --random 1 --blur 1e6 -o views2", dir);
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_TRUE(has(b.out, "--blur: expected a finite number >= 0 and <= 50 [px]")) << b.out;
  expectNoInternals(b.out);
}

TEST(Hostile, ImageFormationOptionsAreCheckedBeforeAnythingIsWritten) {
  const fs::path dir = test::scratchDir("h");
  const Result both = armcal("render --random 1 --defocus 2 --motion 3 10 -o v1", dir);
  EXPECT_EQ(both.code, 2) << both.out;
  EXPECT_TRUE(has(both.out, "--defocus and --motion: give one of them")) << both.out;
  EXPECT_FALSE(fs::exists(dir / "v1" / "view_000.png"));
  const Result gamma = armcal("render --random 1 --gamma 0 -o v2", dir);
  EXPECT_EQ(gamma.code, 2) << gamma.out;
  EXPECT_TRUE(has(gamma.out, "--gamma: expected a finite number >= 0.1 and <= 10")) << gamma.out;
  const Result read = armcal("render --random 1 --read-noise 5 -o v3", dir);
  EXPECT_EQ(read.code, 2) << read.out;
  EXPECT_TRUE(has(read.out, "--read-noise: needs --shot-gain")) << read.out;
  const Result bayer = armcal("render --random 1 --bayer rgbg -o v4", dir);
  EXPECT_EQ(bayer.code, 2) << bayer.out;
  EXPECT_TRUE(has(bayer.out, "--bayer")) << bayer.out;
  const Result jpeg = armcal("simulate --camera-preset paper --map-preset paper_a --poses 3 --jpeg 101 -o sim", dir);
  EXPECT_EQ(jpeg.code, 2) << jpeg.out;
  EXPECT_TRUE(has(jpeg.out, "--jpeg: expected a whole number >= 0 and <= 100")) << jpeg.out;
  EXPECT_FALSE(fs::exists(dir / "sim" / "dataset.yaml"));
  for (const Result* r : {&both, &gamma, &read, &bayer, &jpeg}) expectNoInternals(r->out);
  // Accepted: the truth file records the models and the shifted camera.
  const Result ok = armcal(
      "render --pose 0,0,0,-0.05,-0.07,1.2 --blur 1 --motion 2 30 --bayer rggb --shot-gain 0.05 "
      "--gamma 2.2 --jpeg 90 --shift 0.25 -0.5 -o v5",
      dir);
  ASSERT_EQ(ok.code, 0) << ok.out;
  const std::string truth = test::readFile(dir / "v5" / "view_000.json");
  EXPECT_TRUE(has(truth, "\"format_version\": 2")) << truth.substr(0, 200);
  EXPECT_TRUE(has(truth, "\"jpeg_quality\": 90"));
  EXPECT_TRUE(has(truth, "\"cx\": 1239.25")) << truth.substr(0, 600);
}

TEST(Hostile, PlotArmAzimuthNanIsRefused) {
  const fs::path dir = test::scratchDir("h");
  const Result r = armcal("plot-arm --q \"0 0 0 0 0\" --azimuth-deg nan -o arm.svg", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "--azimuth-deg: expected a finite number")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "arm.svg"));
}

TEST(Hostile, CalibrateHugeSquareIsRefusedWithoutOpenCvText) {
  const fs::path dir = test::scratchDir("h");
  cv::imwrite((dir / "a.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(200)));
  const Result r = armcal("calibrate --cols 9 --rows 6 --square 1e300 -o cam.yaml a.png", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "--square: expected a finite number > 0 and <= 10 [m]")) << r.out;
  expectNoInternals(r.out);
}

TEST(Hostile, TrackTinyOverlayScaleIsRefused) {
  const fs::path dir = test::scratchDir("h");
  const Result r = armcal("track --camera c.yaml --hand-eye h.yaml --overlay-scale 1e-9 frames -o j.csv", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "--overlay-scale: expected a finite number >= 0.01 and <= 1")) << r.out;
  expectNoInternals(r.out);
}

TEST(Hostile, CameraFileWithHugeWidthOrBadMatrixIsRefused) {
  const fs::path dir = test::scratchDir("h");
  writeCamera(dir / "wide.yaml", "600, 0, 319.5, 0, 600, 239.5, 0, 0, 1", "99999999999");
  const Result w = armcal("camera wide.yaml", dir);
  EXPECT_EQ(w.code, 2) << w.out;
  EXPECT_TRUE(has(w.out, "wide.yaml")) << w.out;
  EXPECT_TRUE(has(w.out, "image_width")) << w.out;
  EXPECT_FALSE(has(w.out, "1215752191 x")) << w.out;
  writeCamera(dir / "row.yaml", "600, 0, 319.5, 0, 600, 239.5, 0.5, 0, 2");
  const Result k = armcal("camera row.yaml", dir);
  EXPECT_EQ(k.code, 2) << k.out;
  EXPECT_TRUE(has(k.out, "row.yaml: camera_matrix: expected the last row 0 0 1")) << k.out;
  // A matrix OpenCV cannot even parse (4 values for 3x3): exit 2, no OpenCV text.
  writeCamera(dir / "short.yaml", "600, 0, 319.5, 0");
  const Result s = armcal("camera short.yaml", dir);
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_TRUE(has(s.out, "short.yaml")) << s.out;
  expectNoInternals(s.out);
}

// ---------------------------------------------------------------------------------------------
// Output safety.

TEST(Hostile, DetectJsonOntoItsImageIsRefusedEvenWithForce) {
  const fs::path dir = test::scratchDir("h");
  writeCamera(dir / "cam.yaml");
  cv::imwrite((dir / "img.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(200)));
  const std::string before = test::readFile(dir / "img.png");
  const Result r = armcal("detect --camera cam.yaml --map paper_a img.png --json ./img.png --force", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "refusing to write an output onto the input")) << r.out;
  EXPECT_EQ(test::readFile(dir / "img.png"), before);
  // A hard link to the input is the same file.
  fs::create_hard_link(dir / "img.png", dir / "link.json");
  const Result h = armcal("detect --camera cam.yaml --map paper_a img.png --json link.json --force", dir);
  EXPECT_EQ(h.code, 2) << h.out;
  EXPECT_EQ(test::readFile(dir / "img.png"), before);
}

TEST(Hostile, CalibrateOutputOntoAnImageIsRefused) {
  const fs::path dir = test::scratchDir("h");
  cv::imwrite((dir / "a.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(200)));
  const std::string before = test::readFile(dir / "a.png");
  const Result r = armcal("calibrate --cols 9 --rows 6 --square 0.02 -o a.png a.png --force", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "a.png: refusing to write an output onto the input")) << r.out;
  EXPECT_EQ(test::readFile(dir / "a.png"), before);
}

TEST(Hostile, TwoOutputsOnOnePathAreRefused) {
  const fs::path dir = test::scratchDir("h");
  std::ofstream(dir / "img.png") << "not looked at";
  const Result r = armcal(
      "estimate --robot phantomx_reactor --camera c.yaml --map paper_a --hand-eye h.yaml "
      "img.png --reading 0,0,0,0,0 -o X --json X --force",
      dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "two outputs on one path")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "X"));
}

TEST(Hostile, InputsWithTheSameNameDoNotOverwriteEachOthersOutputs) {
  const fs::path dir = test::scratchDir("h");
  writeCamera(dir / "cam.yaml");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  cv::imwrite((dir / "a" / "img.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(100)));
  cv::imwrite((dir / "b" / "img.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(200)));
  const Result u = armcal("undistort --camera cam.yaml -o und a/img.png b/img.png", dir);
  EXPECT_EQ(u.code, 2) << u.out;
  EXPECT_TRUE(has(u.out, "a/img.png")) << u.out;
  EXPECT_TRUE(has(u.out, "b/img.png")) << u.out;
  EXPECT_TRUE(!fs::exists(dir / "und") || fs::is_empty(dir / "und"));
  const Result d = armcal("detect --camera cam.yaml --map paper_a --overlay ov a/img.png b/img.png", dir);
  EXPECT_EQ(d.code, 2) << d.out;
  EXPECT_TRUE(has(d.out, "same output")) << d.out;
  EXPECT_TRUE(!fs::exists(dir / "ov") || fs::is_empty(dir / "ov"));
}

TEST(Hostile, ForceReplacesOnlyRegularFiles) {
  const fs::path dir = test::scratchDir("h");
  ASSERT_EQ(::mkfifo((dir / "fifo.yaml").c_str(), 0644), 0);
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "target.yaml") << "keep me\n";
  fs::create_symlink(dir / "real" / "target.yaml", dir / "link.yaml");
  for (const char* out : {"fifo.yaml", "link.yaml"}) {
    const Result r = armcal(std::string("camera --preset paper -o ") + out + " --force", dir);
    EXPECT_EQ(r.code, 2) << out << ": " << r.out;
    EXPECT_TRUE(has(r.out, "--force replaces only regular files")) << r.out;
  }
  EXPECT_TRUE(fs::is_fifo(dir / "fifo.yaml"));
  EXPECT_TRUE(fs::is_symlink(dir / "link.yaml"));
  EXPECT_EQ(test::readFile(dir / "real" / "target.yaml"), "keep me\n");
  const Result d = armcal("camera --preset paper -o real --force", dir);
  EXPECT_EQ(d.code, 2) << d.out;
  EXPECT_TRUE(fs::is_directory(dir / "real"));
  // A regular file is replaced with --force.
  std::ofstream(dir / "old.yaml") << "old\n";
  const Result ok = armcal("camera --preset paper -o old.yaml --force", dir);
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(test::readFile(dir / "old.yaml"), "old\n");
}

TEST(Hostile, DemoRefusesAFolderThatIsNotItsOwn) {
  const fs::path dir = test::scratchDir("h");
  fs::create_directories(dir / "mine" / "inputs");
  std::ofstream(dir / "mine" / "inputs" / "thesis.txt") << "my thesis\n";
  std::ofstream(dir / "mine" / "notes.txt") << "notes\n";
  const Result r = armcal("demo --quick -o mine", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "mine")) << r.out;
  EXPECT_EQ(test::readFile(dir / "mine" / "inputs" / "thesis.txt"), "my thesis\n");
  EXPECT_EQ(joined(filesIn(dir / "mine")), "inputs notes.txt ");
  EXPECT_EQ(joined(filesIn(dir / "mine" / "inputs")), "thesis.txt ");
}

// ---------------------------------------------------------------------------------------------
// Resource bounds.

TEST(Hostile, HugeGridMapIsRefusedAtOnce) {
  const fs::path dir = test::scratchDir("h");
  const Result m = armcal("map make --grid 100000x100000 --size 0.04 --pitch 0.05,0.05 -o big.yaml", dir);
  EXPECT_EQ(m.code, 2) << m.out;
  EXPECT_TRUE(has(m.out, "dictionary")) << m.out;
  EXPECT_FALSE(fs::exists(dir / "big.yaml"));
  std::ofstream(dir / "grid.yaml") << "format: armcal.marker_map\nformat_version: 1\nname: big\n"
                                      "dictionary: DICT_4X4_50\nmarker_size: 0.04\ngrid:\n  cols: 100000\n"
                                      "  rows: 100000\n  pitch: [0.05, 0.05]\n  first_id: 0\n  order: column\n";
  const Result s = armcal("map show grid.yaml", dir);
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_TRUE(has(s.out, "grid.yaml")) << s.out;
}

TEST(Hostile, ImageBeyondThePixelLimitIsRefusedAtOnce) {
  const fs::path dir = test::scratchDir("h");
  {
    const cv::Mat blank(20000, 20000, CV_8UC1, cv::Scalar(255));
    ASSERT_TRUE(cv::imwrite((dir / "blank.png").string(), blank, {cv::IMWRITE_PNG_COMPRESSION, 1}));
  }
  const Result r = armcal("calibrate --cols 9 --rows 6 --square 0.02 -o cam.yaml blank.png", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "blank.png: 20000x20000")) << r.out;
  EXPECT_TRUE(has(r.out, "--max-megapixels")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "cam.yaml"));
}

// ---------------------------------------------------------------------------------------------
// Internals and codec chatter.

TEST(Hostile, UnknownSubcommandSaysSo) {
  const fs::path dir = test::scratchDir("h");
  const Result r = armcal("calibrat -o x", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "unknown command 'calibrat'")) << r.out;
  expectNoInternals(r.out);
}

TEST(Hostile, FileSystemAndFileBufErrorsAreTranslated) {
  const fs::path dir = test::scratchDir("h");
  std::ofstream(dir / "file") << "x\n";
  const Result r = armcal("render --random 1 -o file/views", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "file/views")) << r.out;
  expectNoInternals(r.out);
  fs::create_directories(dir / "adir");
  const Result m = armcal("map show adir", dir);
  EXPECT_EQ(m.code, 2) << m.out;
  EXPECT_TRUE(has(m.out, "adir")) << m.out;
  expectNoInternals(m.out);
}

TEST(Hostile, CodecWarningsBecomeArmcalWarnings) {
  const fs::path dir = test::scratchDir("h");
  writeCamera(dir / "cam.yaml");
  const cv::Mat img(480, 640, CV_8UC1, cv::Scalar(180));
  // A PNG with a damaged ancillary chunk (bad CRC): libpng warns and decodes it.
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  const std::vector<uchar> text = {0, 0, 0, 4, 't', 'E', 'X', 't', 'a', 0, 'b', 'c', 0xde, 0xad, 0xbe, 0xef};
  png.insert(png.end() - 12, text.begin(), text.end());  // before IEND
  std::ofstream(dir / "crc.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  // A JPEG with damaged entropy-coded data: libjpeg warns "Corrupt JPEG data".
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 255);
  std::vector<uchar> jpg;
  cv::imencode(".jpg", noise, jpg);
  for (std::size_t i = jpg.size() / 2; i < jpg.size() / 2 + 64; ++i) jpg[i] = 0xFF;
  std::ofstream(dir / "bad.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(jpg.data()), static_cast<std::streamsize>(jpg.size()));
  const Result r = armcal("detect --camera cam.yaml --map paper_a crc.png bad.jpg", dir);
  expectNoInternals(r.out);
  EXPECT_TRUE(has(r.out, "armcal detect: warning: PNG decoder")) << r.out;
  EXPECT_TRUE(has(r.out, "armcal detect: warning: JPEG decoder")) << r.out;
}

TEST(Hostile, CalibrateOnAFullDiskLeavesNoOutputAndCanBeRerun) {
  const fs::path dir = test::scratchDir("h");
  writeCamera(dir / "cam.yaml");
  const Result v = armcal(
      "render --camera cam.yaml --cols 9 --rows 6 --square 0.025 --random 6 --distance 0.5 0.8 "
      "--noise 1 -o views",
      dir);
  ASSERT_EQ(v.code, 0) << v.out;
  const std::string calibrate = "calibrate --cols 9 --rows 6 --square 0.025 -o out.yaml --json out.json views/*.png";
  // 8 blocks of 512 bytes: the camera file fits, the JSON report does not.
  const Result r = armcal(calibrate, dir, "trap '' XFSZ; ulimit -f 8;");
  EXPECT_NE(r.code, 0) << r.out;
  expectNoInternals(r.out);
  EXPECT_FALSE(fs::exists(dir / "out.yaml")) << "a failed calibrate leaves none of its files";
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  EXPECT_EQ(joined(filesIn(dir)), "cam.yaml views ") << "no temporaries left";
  const Result again = armcal(calibrate, dir);
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_GT(fs::file_size(dir / "out.json"), 4096u) << "the limit above must cut the JSON report";
}

// ---------------------------------------------------------------------------------------------
// Cases that need a dataset: a small simulated study (14 samples, 0.4-scale paper camera).

class HostileDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ =
        new fs::path(fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / ("Hostile.study." + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    study_ = new test::Study(test::makeStudy(14, 5, test::scaledPaperCamera(0.4)));
    writeSimulatedDataset(*root_ / "sim", study_->options, study_->plan, Overwrite::kRefuse, {});
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*root_, ec);
    delete study_;
    delete root_;
  }
  /// A private copy of the dataset in a fresh scratch folder.
  static fs::path copyDataset(const fs::path& dir) {
    fs::copy(*root_ / "sim", dir / "ds", fs::copy_options::recursive);
    return dir / "ds";
  }
  static std::string setupArgs() {
    const fs::path sim = *root_ / "sim";
    return "--robot '" + (sim / "robot_true.yaml").string() + "' --camera '" + (sim / "camera.yaml").string() +
           "' --map '" + (sim / "map.yaml").string() + "' --hand-eye '" + (sim / "truth.yaml").string() + "'";
  }
  /// A run config on the shared dataset, with `extra` appended.
  static void writeRunConfig(const fs::path& p, const std::string& extra = "") {
    std::ofstream(p) << "format: armcal.run_config\nformat_version: 1\nname: t\ncamera:\n  file: '"
                     << (*root_ / "sim" / "camera.yaml").string() << "'\ndataset: '" << (*root_ / "sim").string()
                     << "'\n"
                     << extra;
  }
  static fs::path* root_;
  static test::Study* study_;
};
fs::path* HostileDataset::root_ = nullptr;
test::Study* HostileDataset::study_ = nullptr;

// ulimit -f counts 512-byte blocks in dash; SIGXFSZ ignored so a write past it fails with EFBIG,
// as a full disk fails with ENOSPC.
std::string diskFull(int blocks) { return "trap '' XFSZ; ulimit -f " + std::to_string(blocks) + ";"; }

TEST_F(HostileDataset, RunConfigJointSigmaDegNegativeIsRefused) {
  const fs::path dir = test::scratchDir("h");
  writeRunConfig(dir / "run.yaml", "identification:\n  joint_sigma_deg: -1\n");
  const Result r = armcal("run run.yaml -o out", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "identification: field 'joint_sigma_deg': expected a finite number >= 0")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(HostileDataset, RunRefusesAFolderWithAForeignRunJson) {
  const fs::path dir = test::scratchDir("h");
  writeRunConfig(dir / "run.yaml");
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "run.json") << "{\"mine\": true}\n";
  std::ofstream(dir / "out" / "report.html") << "<p>my report</p>\n";
  const Result r = armcal("run run.yaml -o out --force", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "run record")) << r.out;
  EXPECT_EQ(test::readFile(dir / "out" / "report.html"), "<p>my report</p>\n");
  EXPECT_EQ(joined(filesIn(dir / "out")), "report.html run.json ");
}

TEST_F(HostileDataset, MapFileWithHalfTheMarkerSizeFailsTheScaleGate) {
  const fs::path dir = test::scratchDir("h");
  MarkerMap map = loadMarkerMap(*root_ / "sim" / "map.yaml");
  for (auto& m : map.markers) m.size *= 0.5;
  saveMarkerMap(dir / "half.yaml", map, Overwrite::kRefuse);
  const Result r = armcal("detect --camera '" + (*root_ / "sim" / "camera.yaml").string() + "' --map half.yaml '" +
                              (*root_ / "sim" / "images" / "s000.png").string() + "'",
                          dir);
  EXPECT_EQ(r.code, 7) << r.out;
  EXPECT_TRUE(has(r.out, "disagree about scale")) << r.out;
  EXPECT_TRUE(has(r.out, "marker size in the map file")) << r.out;
}

TEST_F(HostileDataset, IdentifySwappedImagesFailTheFitPlausibilityGate) {
  const fs::path dir = test::scratchDir("h");
  const fs::path ds = copyDataset(dir);
  fs::rename(ds / "images" / "s002.png", ds / "images" / "tmp.png");
  fs::rename(ds / "images" / "s009.png", ds / "images" / "s002.png");
  fs::rename(ds / "images" / "tmp.png", ds / "images" / "s009.png");
  const Result r = armcal("identify ds -o out --folds 0", dir);
  EXPECT_EQ(r.code, 7) << r.out;
  EXPECT_TRUE(has(r.out, "s002")) << r.out;
  EXPECT_TRUE(has(r.out, "s009")) << r.out;
  EXPECT_TRUE(has(r.out, "swapped")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out" / "identification.yaml"));
}

TEST_F(HostileDataset, IdentifyMissingImageIsFoundBeforeAnyWork) {
  const fs::path dir = test::scratchDir("h");
  const fs::path ds = copyDataset(dir);
  fs::remove(ds / "images" / "s011.png");
  const Result r = armcal("identify ds -o out", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "s011.png")) << r.out;
  EXPECT_FALSE(has(r.out, "detect [")) << "the missing image must be found before detection starts:\n" << r.out;
}

TEST_F(HostileDataset, EstimateDatasetMissingImageIsFoundBeforeAnyWork) {
  const fs::path dir = test::scratchDir("h");
  const fs::path ds = copyDataset(dir);
  fs::remove(ds / "images" / "s012.png");
  const Result r = armcal("estimate " + setupArgs() + " --dataset ds -o est.csv", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "s012.png")) << r.out;
  EXPECT_FALSE(has(r.out, "estimate [")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "est.csv"));
}

TEST_F(HostileDataset, DatasetWithAnUnknownFieldIsRefused) {
  const fs::path dir = test::scratchDir("h");
  const fs::path ds = copyDataset(dir);
  std::ofstream(ds / "dataset.yaml", std::ios::app) << "colour_space: sRGB\n";
  const Result r = armcal("identify ds -o out", dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "colour_space")) << r.out;
}

TEST_F(HostileDataset, IdentifyOnAFullDiskLeavesNoOutputAndCanBeRerun) {
  const fs::path dir = test::scratchDir("h");
  copyDataset(dir);
  const Result r = armcal("identify ds -o out --folds 0", dir, diskFull(16));
  EXPECT_NE(r.code, 0) << r.out;
  expectNoInternals(r.out);
  EXPECT_TRUE(!fs::exists(dir / "out") || filesIn(dir / "out").empty()) << joined(filesIn(dir / "out"));
  const Result again = armcal("identify ds -o out --folds 0", dir);
  EXPECT_EQ(again.code, 0) << again.out;
}

TEST_F(HostileDataset, EstimateOnAFullDiskLeavesNoOutput) {
  const fs::path dir = test::scratchDir("h");
  copyDataset(dir);
  const Result r = armcal("estimate " + setupArgs() + " --dataset ds -o est.csv --json est.json", dir, diskFull(8));
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir / "est.csv"));
  EXPECT_FALSE(fs::exists(dir / "est.json"));
  EXPECT_EQ(joined(filesIn(dir)), "ds ") << "no temporaries left";
}

TEST_F(HostileDataset, TrackOnAFullDiskLeavesNoCutLineAndNoPartialSet) {
  const fs::path dir = test::scratchDir("h");
  const Result r =
      armcal("track " + setupArgs() + " '" + (*root_ / "sim" / "images").string() + "' -o j.csv --json j.json", dir,
             diskFull(4));
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_EQ(joined(filesIn(dir)), "") << "a failed track leaves none of its files";
}

/// Tracks 1000 frames in a fresh folder with SIGTERM delivered by `prefix`, and checks that the
/// interrupted run wrote every output complete and left no hidden temporary.
void expectCleanSigtermStop(const fs::path& root, const std::string& setup_args, const std::string& prefix) {
  const fs::path dir = test::scratchDir("h");
  fs::create_directories(dir / "frames");
  for (int k = 0; k < 1000; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", k);
    char src[32];
    std::snprintf(src, sizeof src, "s%03d.png", k % 14);
    fs::create_symlink(root / "sim" / "images" / src, dir / "frames" / name);
  }
  const Result r = armcal("track " + setup_args + " frames -o j.csv --overlay o.avi --json j.json", dir, prefix);
  EXPECT_EQ(r.code, 143) << r.out;
  EXPECT_EQ(joined(filesIn(dir)), "frames j.csv j.json o.avi ") << "complete outputs, no hidden partial file";
  const std::string csv = test::readFile(dir / "j.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  nlohmann::json summary;
  EXPECT_NO_THROW(summary = nlohmann::json::parse(test::readFile(dir / "j.json")));
  EXPECT_TRUE(summary.is_object());
}

TEST_F(HostileDataset, TrackSigtermFinishesTheFrameAndWritesEverything) {
  // timeout (without --foreground) sends SIGTERM to armcal and then to its process group: two copies.
  expectCleanSigtermStop(*root_, setupArgs(), "timeout -s TERM --preserve-status 4");
}

TEST_F(HostileDataset, TwoCopiesOfSigtermCloseTogetherStopCleanly) {
  // The second copy arrives after the handler ran for the first (20 ms later): still one stop.
  expectCleanSigtermStop(*root_, setupArgs(),
                         "sh -c '\"$0\" \"$@\" & p=$!; sleep 4; kill -TERM $p; sleep 0.02; kill -TERM $p; wait $p'");
}

// undistort writes its images and --output-camera as one set: on a full disk (here: the second
// image, noisy, is past the file-size limit; the first, flat, fits) neither the first image nor the
// camera file is left, and the same command then runs.
TEST(Hostile, UndistortOnAFullDiskLeavesNoOutputAndCanBeRerun) {
  const fs::path dir = test::scratchDir("h");
  writeCamera(dir / "cam.yaml");
  CameraModel cam = loadCamera(dir / "cam.yaml");
  fs::create_directories(dir / "in");
  ASSERT_TRUE(
      cv::imwrite((dir / "in" / "a_flat.png").string(), cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(128))));
  cv::Mat noisy(cam.height, cam.width, CV_8UC1);
  cv::randu(noisy, 0, 255);
  ASSERT_TRUE(cv::imwrite((dir / "in" / "b_noisy.png").string(), noisy));
  const std::string undistort =
      "undistort --camera cam.yaml -o out --output-camera out/pinhole.yaml in/a_flat.png in/b_noisy.png";
  const Result r = armcal(undistort, dir, "trap '' XFSZ; ulimit -f 16;");
  EXPECT_NE(r.code, 0) << r.out;
  expectNoInternals(r.out);
  EXPECT_TRUE(has(r.out, "b_noisy.png")) << r.out;
  EXPECT_EQ(joined(filesIn(dir / "out")), "") << "a failed undistort leaves none of its files, no temporaries";
  const Result again = armcal(undistort, dir);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_LT(fs::file_size(dir / "out" / "a_flat.png"), 16u * 512) << "the flat image fits under the limit above";
  EXPECT_GT(fs::file_size(dir / "out" / "b_noisy.png"), 16u * 512) << "the limit above must cut the noisy image";
  EXPECT_TRUE(fs::exists(dir / "out" / "pinhole.yaml"));
}

}  // namespace
}  // namespace armcal
