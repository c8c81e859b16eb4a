// `armcal estimate` and `armcal track` end to end on a simulated study (ident's simulator writes the
// dataset: true arm, quantised readings, rendered images, truth.yaml with ee_T_cam and base_T_map).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "armcal/calibration/dataset.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "estimation/estimation_study.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;
using armcal::units::kRadPerDeg;

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun armcal(const std::string& args, const fs::path& dir, const std::string& prefix = "") {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && " + prefix + "'" + ARMCAL_EXE + "' " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readTextFile(out);
  r.err = readTextFile(err);
  return r;
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// Fields of one CSV line (commas outside quotes + 1).
std::size_t commas(const std::string& s) {
  std::size_t n = 0;
  bool quoted = false;
  for (char c : s) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

std::string sampleImage(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "s%03zu.png", k);
  return name;
}

// One simulated study shared by the tests: the paper camera at 0.4 scale (972x794: MJPG needs even
// sizes), same field of view.
class CliEstimate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs every TEST in its own process, in parallel with -j.
    root_ = new fs::path(fs::path(ARMCAL_BINARY_DIR) / "test-scratch" /
                         ("CliEstimate.study." + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    study_ = new test::Study(test::makeStudy(6, 2, test::scaledPaperCamera(0.4)));
    writeSimulatedDataset(*root_ / "sim", study_->options, study_->plan, Overwrite::kRefuse, {});
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*root_, ec);
    delete study_;
    delete root_;
  }
  static std::string setupArgs() {
    const fs::path sim = *root_ / "sim";
    return "--robot '" + (sim / "robot_true.yaml").string() + "' --camera '" + (sim / "camera.yaml").string() +
           "' --map '" + (sim / "map.yaml").string() + "' --hand-eye '" + (sim / "truth.yaml").string() + "'";
  }
  // The dataset's images as an MJPG video; a blank frame is inserted before sample `blank_at`.
  static void writeVideo(const fs::path& avi, int blank_at, cv::Size size = {}) {
    const cv::Size cam(study_->options.camera.width, study_->options.camera.height);
    const cv::Size s = size.width ? size : cam;
    cv::VideoWriter w(avi.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 23, s, false);
    ASSERT_TRUE(w.isOpened());
    for (std::size_t k = 0; k < study_->plan.samples.size(); ++k) {
      if (static_cast<int>(k) == blank_at) w.write(cv::Mat(s, CV_8UC1, cv::Scalar(128)));
      cv::Mat img = cv::imread((*root_ / "sim" / "images" / sampleImage(k)).string(), cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(img.empty()) << "dataset image " << k;
      if (s != cam) cv::resize(img, img, s);
      w.write(img);
    }
  }
  static fs::path* root_;
  static test::Study* study_;
};
fs::path* CliEstimate::root_ = nullptr;
test::Study* CliEstimate::study_ = nullptr;

TEST_F(CliEstimate, DatasetWithTheTrueModelMatchesTheTruth) {
  const fs::path dir = test::scratchDir("run");
  const fs::path sim = *root_ / "sim";
  const std::string args = "estimate --dataset '" + sim.string() + "' --robot '" + (sim / "robot_true.yaml").string() +
                           "' --hand-eye '" + (sim / "truth.yaml").string() + "' -o est.csv --json est.json";
  const CliRun r = armcal(args, dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("Per-joint accuracy"), std::string::npos) << r.out;
  const auto csv = lines(dir / "est.csv");
  ASSERT_EQ(csv.size(), 1 + study_->plan.samples.size());
  EXPECT_NE(csv[0].find("q1-reading [rad]"), std::string::npos) << csv[0];
  EXPECT_NE(csv[0].find("q1-truth [rad]"), std::string::npos) << csv[0];
  const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "est.json"));
  EXPECT_EQ(j["format"], "armcal.estimates");
  ASSERT_EQ(j["estimates"].size(), study_->plan.samples.size());
  for (std::size_t k = 0; k < j["estimates"].size(); ++k) {
    const auto& e = j["estimates"][k];
    ASSERT_EQ(e["status"], "ok") << e["message"];
    for (int i = 0; i < 5; ++i) {
      const double err = e["minus_truth"][i].get<double>();
      const double sigma = e["sigma"][i].get<double>();
      EXPECT_LT(std::abs(err), 0.1 * kRadPerDeg) << "sample " << k << " joint " << i + 1;
      EXPECT_LT(std::abs(err), 4 * sigma + 1e-5) << "sample " << k << " joint " << i + 1;
      EXPECT_NEAR(e["truth"][i].get<double>(), study_->plan.samples[k].q_true[i], 1e-9);
    }
  }
  // An existing output is refused without --force and left untouched.
  const std::string before = readTextFile(dir / "est.csv");
  const CliRun again = armcal(args, dir);
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_NE(again.err.find("est.csv"), std::string::npos) << again.err;
  EXPECT_EQ(readTextFile(dir / "est.csv"), before);
}

TEST_F(CliEstimate, ImagesWithAReadingAndBadInputs) {
  const fs::path dir = test::scratchDir("run");
  const fs::path img = *root_ / "sim" / "images" / sampleImage(0);
  const Eigen::VectorXd q = study_->plan.samples[0].q_read / kRadPerDeg;
  std::string reading;
  for (int i = 0; i < 5; ++i) reading += (i ? "," : "") + std::to_string(q[i]);
  CliRun r =
      armcal("estimate " + setupArgs() + " '" + img.string() + "' --reading " + reading + " --deg --json e.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "e.json"));
  EXPECT_EQ(j["estimates"][0]["status"], "ok");
  EXPECT_LT(std::abs(j["estimates"][0]["minus_reading"][0].get<double>()), 0.5 * kRadPerDeg);

  r = armcal("estimate " + setupArgs() + " '" + img.string() + "' --reading 1,2,3", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--reading: expected 5"), std::string::npos) << r.err;
  r = armcal("estimate --robot phantomx_reactor --camera '" + (*root_ / "sim" / "camera.yaml").string() +
                 "' --map paper_a --hand-eye missing.yaml '" + img.string() + "'",
             dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  // A blank image: the map is not found (exit 3), the outputs still say so.
  cv::imwrite((dir / "blank.png").string(),
              cv::Mat(study_->options.camera.height, study_->options.camera.width, CV_8UC1, cv::Scalar(200)));
  r = armcal("estimate " + setupArgs() + " blank.png -o b.csv", dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(readTextFile(dir / "b.csv").find("map_not_found"), std::string::npos);
  // An image of another size is refused, naming both sizes.
  cv::imwrite((dir / "small.png").string(), cv::Mat(240, 320, CV_8UC1, cv::Scalar(200)));
  r = armcal("estimate " + setupArgs() + " small.png", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("320x240"), std::string::npos) << r.err;
}

// A camera file without an image size (OpenCV's tutorial files) is refused with the hint, and with
// --image-size it gives exactly the estimate of the complete file.
TEST_F(CliEstimate, CameraFileWithoutImageSizeTakesImageSize) {
  const fs::path dir = test::scratchDir("run");
  const fs::path sim = *root_ / "sim";
  std::string text;
  for (const std::string& l : lines(sim / "camera.yaml")) {
    if (l.rfind("image_width:", 0) != 0 && l.rfind("image_height:", 0) != 0) text += l + "\n";
  }
  ASSERT_EQ(text.find("image_width"), std::string::npos);
  writeTextAtomically(dir / "nosize.yaml", text, Overwrite::kAllow);
  const std::string img = "'" + (sim / "images" / sampleImage(1)).string() + "'";
  const std::string rest = " --robot '" + (sim / "robot_true.yaml").string() + "' --map '" +
                           (sim / "map.yaml").string() + "' --hand-eye '" + (sim / "truth.yaml").string() + "' " + img;
  CliRun r = armcal("estimate --camera nosize.yaml" + rest + " --json a.json", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--image-size WxH"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a.json"));
  const std::string size =
      std::to_string(study_->options.camera.width) + "x" + std::to_string(study_->options.camera.height);
  r = armcal("estimate --camera nosize.yaml --image-size " + size + rest + " --json a.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = armcal("estimate --camera '" + (sim / "camera.yaml").string() + "'" + rest + " --json b.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(readTextFile(dir / "a.json"));
  const nlohmann::json b = nlohmann::json::parse(readTextFile(dir / "b.json"));
  EXPECT_EQ(a["estimates"], b["estimates"]);
  r = armcal("estimate --camera nosize.yaml --image-size 972" + rest, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--image-size: expected WxH"), std::string::npos) << r.err;
}

TEST_F(CliEstimate, UnreachablePoseIsReportedWithItsResidual) {
  const fs::path dir = test::scratchDir("run");
  const test::Study& s = *study_;
  const SimulatedSample& sample = s.plan.samples[1];
  RobotData data(s.plan.truth);
  const Pose base_T_ee = forwardKinematics(s.plan.truth, data, sample.q_true);
  const Eigen::Vector3d axis = base_T_ee.linear().col(2).cross(data.base_T_frame[1].linear().col(2)).normalized();
  Pose tilted = base_T_ee;
  tilted.linear() = Eigen::AngleAxisd(4 * kRadPerDeg, axis).toRotationMatrix() * base_T_ee.linear();
  const Pose cam_T_map = (tilted * s.options.ee_T_cam).inverse() * s.options.base_T_map;
  const RenderOptions ro = s.options.render;
  cv::imwrite((dir / "tilted.png").string(),
              renderPlanarTarget(s.options.camera, MarkerMapTexture(s.options.map), cam_T_map, ro));
  const CliRun r = armcal("estimate " + setupArgs() + " tilted.png --json t.json", dir);
  EXPECT_EQ(r.code, 4) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot put the camera"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "t.json"));
  EXPECT_EQ(j["estimates"][0]["status"], "unreachable");
  EXPECT_EQ(j["estimates"][0]["chosen"], -1);
  EXPECT_GT(j["estimates"][0]["solutions"][0]["rms_px"].get<double>(), 1.0);
}

TEST_F(CliEstimate, TrackVideoWithAFrameWithoutTheMap) {
  const fs::path dir = test::scratchDir("run");
  writeVideo(dir / "run.avi", 3);
  const CliRun r =
      armcal("track " + setupArgs() + " run.avi -o joints.csv --overlay overlay.avi --json track.json", dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const std::size_t n = study_->plan.samples.size() + 1;
  const auto csv = lines(dir / "joints.csv");
  ASSERT_EQ(csv.size(), 1 + n);
  EXPECT_NE(csv[0].find("t [s]"), std::string::npos);
  EXPECT_NE(csv[0].find("detect [ms]"), std::string::npos);
  for (const auto& l : csv) EXPECT_EQ(commas(l), commas(csv[0])) << l;
  EXPECT_NE(csv[4].find("map_not_found"), std::string::npos) << csv[4];
  EXPECT_NE(r.out.find("map not found"), std::string::npos);
  // Progress on stderr (a line every ~10 % when stderr is not a terminal), the video's length known.
  EXPECT_NE(r.err.find("track [" + std::to_string(n) + "/" + std::to_string(n) + "] frame " + std::to_string(n - 1)),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("track ["), std::string::npos) << r.out;
  // The frames after the blank one are tracked again and match the truth.
  const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "track.json"));
  ASSERT_EQ(j["estimates"].size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 3) {
      EXPECT_EQ(j["estimates"][k]["status"], "map_not_found");
      continue;
    }
    const auto& e = j["estimates"][k];
    ASSERT_EQ(e["status"], "ok") << k << e["message"];
    const Eigen::VectorXd& q_true = study_->plan.samples[k < 3 ? k : k - 1].q_true;
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(e["q"][i].get<double>(), q_true[i], 0.2 * kRadPerDeg) << k << " " << i;
    EXPECT_NEAR(e["timestamp_s"].get<double>(), k / 23.0, 1e-9);
  }
  cv::VideoCapture cap((dir / "overlay.avi").string());
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  for (cv::Mat f; cap.read(f);) ++frames;
  EXPECT_EQ(frames, static_cast<int>(n));
  // An existing CSV is refused and left as it was.
  const CliRun again = armcal("track " + setupArgs() + " run.avi -o joints.csv", dir);
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(lines(dir / "joints.csv").size(), 1 + n);
}

TEST_F(CliEstimate, TrackOnAnImageFolderShowsProgress) {
  const fs::path dir = test::scratchDir("run");
  fs::create_directories(dir / "frames");
  const std::size_t n = 4;
  for (std::size_t k = 0; k < n; ++k)
    fs::create_symlink(*root_ / "sim" / "images" / sampleImage(k), dir / "frames" / sampleImage(k));
  const CliRun r = armcal("track " + setupArgs() + " frames -o j.csv", dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  // Every frame of a folder this short is a tenth or more: one progress line each, on stderr.
  for (std::size_t k = 0; k < n; ++k) {
    const std::string line = "track [" + std::to_string(k + 1) + "/" + std::to_string(n) + "] " + sampleImage(k) + "\n";
    EXPECT_NE(r.err.find(line), std::string::npos) << line << r.err;
  }
  EXPECT_EQ(r.out.find("track ["), std::string::npos) << r.out;
  EXPECT_EQ(lines(dir / "j.csv").size(), 1 + n);
}

TEST_F(CliEstimate, TrackRefusesOtherSizesAndCamerasThatCannotOpen) {
  const fs::path dir = test::scratchDir("run");
  writeVideo(dir / "small.avi", -1, cv::Size(320, 240));
  CliRun r = armcal("track " + setupArgs() + " small.avi -o j.csv", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("320x240"), std::string::npos) << r.err;
  EXPECT_NE(
      r.err.find(std::to_string(study_->options.camera.width) + "x" + std::to_string(study_->options.camera.height)),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "j.csv"));
  r = armcal("track " + setupArgs() + " 97 -o j.csv", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("camera '97': cannot be opened"), std::string::npos) << r.err;
}

TEST_F(CliEstimate, TruncatedVideoKeepsWhatWasMeasured) {
  const fs::path dir = test::scratchDir("run");
  writeVideo(dir / "full.avi", -1);
  const std::string bytes = readTextFile(dir / "full.avi");
  std::ofstream(dir / "cut.avi", std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 6 / 10));
  const CliRun r = armcal("track " + setupArgs() + " cut.avi -o j.csv", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  const auto csv = lines(dir / "j.csv");
  EXPECT_GE(csv.size(), 2u);
  EXPECT_LT(csv.size(), 1 + study_->plan.samples.size());
  for (const auto& l : csv) EXPECT_EQ(commas(l), commas(csv[0]));
  EXPECT_NE(r.err.find("ended after"), std::string::npos) << r.err;
}

TEST_F(CliEstimate, CtrlCLeavesACompleteCsv) {
  const fs::path dir = test::scratchDir("run");
  fs::create_directories(dir / "frames");
  for (int k = 0; k < 1000; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", k);
    fs::create_symlink(*root_ / "sim" / "images" / sampleImage(k % 6), dir / "frames" / name);
  }
  const CliRun r =
      armcal("track " + setupArgs() + " frames -o j.csv --overlay o.avi", dir, "timeout -s INT --preserve-status 4 ");
  EXPECT_EQ(r.code, 130) << r.out << r.err;
  const std::string text = readTextFile(dir / "j.csv");
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const auto csv = lines(dir / "j.csv");
  EXPECT_GE(csv.size(), 2u);
  EXPECT_LT(csv.size(), 1001u);
  for (const auto& l : csv) EXPECT_EQ(commas(l), commas(csv[0]));
  EXPECT_TRUE(fs::exists(dir / "o.avi")) << "the overlay is closed and kept on Ctrl-C";
  EXPECT_NE(r.out.find("interrupted"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace armcal
