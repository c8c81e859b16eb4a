// `armcal handeye` with a board as the target (issue 15 §3): `armcal simulate --target charuco:...`
// (and a chessboard) renders the Reactor world with the board face up 0.45 m below the base, a
// 1280×800 camera (fx 1000 px) on the wrist and robot-reported tool poses (±0.2 mm / 0.02° per
// axis); `armcal handeye` detects the board in every image and solves ee_T_cam — checked against the
// issue's target (0.2 mm / 0.05°) and the σ it reports; bad targets refused naming the file and the
// field, a view without the board skipped with its reason, estimate saying it needs a map (identify
// takes a board: tests/cli/test_cli_identify.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "armcal/calibration/dataset.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/units.hpp"
#include "support/cli_run.hpp"
#include "support/pinhole_camera.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;
using armcal::units::kRadPerDeg;
using test::CliRun;
CliRun cli(const std::string& args) { return test::runArmcalCli(args); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

const char* kCharuco = "charuco:squares_x=7,squares_y=5,square=0.04,marker=0.03,dictionary=DICT_5X5_100";
const char* kChessboard = "chessboard:cols=9,rows=6,square=0.03";

class CliHandEyeBoard : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ =
        new fs::path(fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / ("CliHandEyeBoard." + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    saveCamera(*root_ / "wide.yaml", test::pinholeCamera(1280, 800, 1000), CameraFileInfo{}, Overwrite::kAllow);
    for (const auto& [name, target] :
         {std::pair<std::string, std::string>{"charuco", kCharuco}, {"chess", kChessboard}}) {
      const CliRun r = cli("simulate --camera " + q(*root_ / "wide.yaml") + " --target " + target +
                           " --base-T-map 0.2,0,-0.45,-178,-1,15 --poses 30 --held-out 6 --seed 4 --tool-poses "
                           "0.2,0.02 -o " +
                           q(*root_ / name));
      ASSERT_EQ(r.code, 0) << r.output;
    }
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*root_, ec);
    delete root_;
  }
  static fs::path dir(const std::string& name) { return *root_ / name; }
  static nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(test::readFile(p)); }

  /// handeye on a study: the target against the truth, the error inside 4σ per axis.
  static nlohmann::json expectTargets(const std::string& study, double pixel_sigma) {
    const CliRun r = cli("handeye " + q(dir(study)) + " --pixel-sigma " + std::to_string(pixel_sigma) + " -o " +
                         q(dir(study) / "he"));
    EXPECT_EQ(r.code, 0) << r.output;
    const nlohmann::json j = readJson(dir(study) / "he" / "hand_eye.json");
    EXPECT_EQ(j["format_version"], 2);
    EXPECT_TRUE(j["skipped"].empty()) << j["skipped"];
    EXPECT_EQ(j["samples"].size(), 36u);
    const double em = j["truth"]["error"]["ee_T_cam_m"], er = j["truth"]["error"]["ee_T_cam_rad"];
    EXPECT_LT(em, 0.2e-3) << r.output;
    EXPECT_LT(er, 0.05 * kRadPerDeg) << r.output;
    const SimulationTruth truth = loadSimulationTruth(dir(study) / "truth.yaml");
    const Pose X = poseFromRowMajor(j["ee_T_cam"].get<std::vector<double>>(), "ee_T_cam");
    const std::vector<double> sx = j["sigma"]["ee_T_cam_position_m"];
    const Eigen::Vector3d dt = X.translation() - truth.ee_T_cam.translation();
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(dt(k)), 4 * sx[static_cast<std::size_t>(k)]) << "axis " << k;
    EXPECT_TRUE(j["suspect_samples"].empty()) << j["suspect_samples"];
    EXPECT_LT(j["held_out"]["gap_m"].get<double>(), 1e-3);
    return j;
  }
  static fs::path* root_;
};
fs::path* CliHandEyeBoard::root_ = nullptr;

TEST_F(CliHandEyeBoard, TheSimulatedDatasetNamesTheBoardAndNoMap) {
  const Dataset ds = loadDataset(dir("charuco"));
  ASSERT_TRUE(ds.target.has_value());
  EXPECT_EQ(ds.target->kind, PatternKind::kCharuco);
  EXPECT_EQ(ds.target->dictionary_name, "DICT_5X5_100");
  EXPECT_TRUE(ds.map_file.empty());
  EXPECT_FALSE(fs::exists(dir("charuco") / "map.yaml"));
  const std::string yaml = test::readFile(dir("charuco") / "dataset.yaml");
  EXPECT_NE(yaml.find("format_version: 2"), std::string::npos);
  EXPECT_NE(yaml.find("target: {type: charuco, squares_x: 7, squares_y: 5, square: 0.04, marker: 0.03, dictionary: "
                      "DICT_5X5_100}"),
            std::string::npos)
      << yaml;
}

TEST_F(CliHandEyeBoard, ACharucoStudyMeetsTheTargets) {
  const nlohmann::json j = expectTargets("charuco", 0.05);
  EXPECT_EQ(j["target"], "ChArUco 7x5 squares, square 0.04 m, marker 0.03 m, DICT_5X5_100");
  EXPECT_EQ(j["samples"][0]["corners"], j["samples"][0]["markers"]);  // one corner per id
  EXPECT_GE(j["samples"][0]["corners"].get<int>(), 6);
}

TEST_F(CliHandEyeBoard, AChessboardStudyMeetsTheTargets) {
  const nlohmann::json j = expectTargets("chess", 0.05);
  EXPECT_EQ(j["samples"][0]["corners"], 54);
}

TEST_F(CliHandEyeBoard, AViewWithoutTheBoardIsASkippedSampleWithItsReason) {
  const fs::path d = *root_ / "blank_view";
  fs::create_directories(d / "images");
  for (const auto& e : fs::directory_iterator(dir("charuco")))
    if (e.is_regular_file()) fs::copy_file(e.path(), d / e.path().filename());
  for (const auto& e : fs::directory_iterator(dir("charuco") / "images"))
    fs::copy_file(e.path(), d / "images" / e.path().filename());
  cv::imwrite((d / "images" / "s003.png").string(), cv::Mat(800, 1280, CV_8UC1, cv::Scalar(128)));
  const CliRun r = cli("handeye " + q(d) + " -o " + q(d / "he"));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(d / "he" / "hand_eye.json");
  ASSERT_EQ(j["skipped"].size(), 1u);
  EXPECT_EQ(j["skipped"][0]["name"], "s003");
  EXPECT_EQ(j["skipped"][0]["reason"], "no ArUco marker of DICT_5X5_100 found");
  EXPECT_NE(r.output.find("Skipped samples"), std::string::npos);
}

TEST_F(CliHandEyeBoard, BadTargetsAreRefusedNamingTheFileAndTheField) {
  CliRun r = cli("simulate --camera-preset paper --target chessboard:cols=8,rows=6,square=0.03 --poses 3 -o " +
                 q(*root_ / "x"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("looks the same turned by 180 degrees"), std::string::npos) << r.output;
  r =
      cli("simulate --camera-preset paper --target charuco:squares_x=7,squares_y=5,square=0.04,dictionary=DICT_5X5_100 "
          "--poses 3 -o " +
          q(*root_ / "x"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("missing field 'marker'"), std::string::npos) << r.output;
  r = cli(std::string("simulate --camera-preset paper --target ") + kCharuco + " --map-preset paper_a --poses 3 -o " +
          q(*root_ / "x"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not both"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(*root_ / "x" / "dataset.yaml"));

  const fs::path bad = *root_ / "bad";
  fs::create_directories(bad);
  const auto write = [&](const std::string& version, const std::string& target_lines) {
    std::ofstream(bad / "dataset.yaml") << "format: armcal.dataset\nformat_version: " << version
                                        << "\ncamera: camera.yaml\n"
                                        << target_lines
                                        << "samples:\n  - name: s0\n    image: a.png\n"
                                           "    base_T_tool: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  };
  const auto refused = [&](const std::string& expected) {
    const CliRun h = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
    EXPECT_EQ(h.code, 2) << h.output;
    EXPECT_NE(h.output.find((bad / "dataset.yaml").string()), std::string::npos) << h.output;
    EXPECT_NE(h.output.find(expected), std::string::npos) << h.output;
  };
  write("1", "target: {type: chessboard, cols: 9, rows: 6, square: 0.03}\n");
  refused("target: needs format_version: 2");
  write("2", "target: {type: chessboard, cols: 9, rows: 6, square: 0.03, colour: red}\n");
  refused("target: unknown field 'colour'");
  write("2", "target: {type: chessboard, cols: 9, rows: six, square: 0.03}\n");
  refused("target: field 'rows': expected an integer, got 'six'");
  write("2", "target: {type: charuco, squares_x: 5, squares_y: 7, square: 0.04, marker: 0.02, dictionary: DICT_9}\n");
  refused("target: field 'dictionary'");
  write("2", "target: {type: chessboard, cols: 9, rows: 6, square: 0.03}\nmap: map.yaml\n");
  refused("either as 'map' (a marker map file) or as 'target' (a board), not both");
  write("2", "");
  refused("missing field 'map' (a marker map file) or 'target'");
  write("2", "target: chessboard:cols=9,rows=6,square=0.03\n");
  refused("target: expected a map {type: chessboard|charuco, ...}");
  EXPECT_FALSE(fs::exists(bad / "out" / "hand_eye.yaml"));
}

// identify takes a board's dataset too (tests/cli/test_cli_identify.cpp); estimate does not yet.
TEST_F(CliHandEyeBoard, TheMapCommandsSayTheyNeedAMap) {
  const CliRun r = cli("estimate --dataset " + q(dir("charuco")) + " --robot phantomx_reactor --hand-eye " +
                       q(*root_ / "none.yaml") + " -o " + q(*root_ / "est.csv"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("this dataset's target is a board (field 'target'); this command needs a marker map "
                          "(`armcal handeye` and `armcal identify` work with a board)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(*root_ / "est.csv"));
}

}  // namespace
}  // namespace armcal
