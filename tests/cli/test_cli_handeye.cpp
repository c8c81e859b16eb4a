// `armcal handeye` end to end on rendered images: `armcal simulate --tool-poses 0.2,0.02` renders
// the Reactor world (camera on the wrist, paper_a on the floor) with robot-reported tool poses
// (true ee pose + Gaussian noise), `armcal handeye` detects the map in every image and solves
// ee_T_cam and base_T_map; checked against the simulation's truth and the σ it reports, the
// hand-eye reader reading its file, determinism, a dataset of poses only and bad datasets.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/core/units.hpp"
#include "support/cli_run.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;
using armcal::units::kRadPerDeg;
using test::CliRun;
CliRun cli(const std::string& args) { return test::runArmcalCli(args); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

class CliHandEye : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / ("CliHandEye." + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    const CliRun r =
        cli("simulate --camera-preset paper --camera-scale 0.5 --map-preset paper_a --poses 30 "
            "--held-out 6 --candidates 1 --seed 4 --tool-poses 0.2,0.02 -o " +
            q(*root_ / "sim"));
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*root_, ec);
    delete root_;
  }
  static fs::path sim() { return *root_ / "sim"; }
  static nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(test::readFile(p)); }
  static fs::path* root_;
};
fs::path* CliHandEye::root_ = nullptr;

TEST_F(CliHandEye, SolvesTheRenderedStudyWithinItsSigma) {
  const CliRun r = cli("handeye " + q(sim()) + " -o " + q(*root_ / "he"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("SHAH"), std::string::npos) << r.output;
  const nlohmann::json j = readJson(*root_ / "he" / "hand_eye.json");
  EXPECT_EQ(j["format"], "armcal.pose_hand_eye_report");
  EXPECT_EQ(j["setup"], "eye_in_hand");
  // Against the truth: within 4σ per axis of the σ it reports (the Reactor world's narrow camera
  // 0.75 m above the map fixes the camera mount less tightly than a bench setup; the 0.2 mm / 0.05°
  // targets are asserted on the bench geometry in tests/calibration/test_pose_hand_eye.cpp).
  const SimulationTruth truth = loadSimulationTruth(sim() / "truth.yaml");
  const Pose X = poseFromRowMajor(j["ee_T_cam"].get<std::vector<double>>(), "ee_T_cam");
  const std::vector<double> sx = j["sigma"]["ee_T_cam_position_m"];
  const Eigen::Vector3d dt = X.translation() - truth.ee_T_cam.translation();
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(dt(k)), 4 * sx[static_cast<std::size_t>(k)]) << "axis " << k;
  EXPECT_LT(j["truth"]["error"]["ee_T_cam_m"].get<double>(), 1e-3) << r.output;
  EXPECT_LT(j["truth"]["error"]["ee_T_cam_rad"].get<double>(), 0.1 * kRadPerDeg) << r.output;
  // The held-out samples, predicted from their robot poses alone, match their images.
  EXPECT_EQ(j["samples"].size(), 36u);
  EXPECT_GT(j["held_out"]["rms_px"].get<double>(), 0);
  EXPECT_LT(j["held_out"]["gap_m"].get<double>(), 2e-3);
  EXPECT_TRUE(j["suspect_samples"].empty()) << j["suspect_samples"];
  // The YAML is a hand-eye file `armcal estimate --hand-eye` reads.
  const HandEye he = loadHandEye(*root_ / "he" / "hand_eye.yaml");
  EXPECT_EQ(he.source_format, "armcal.pose_hand_eye");
  EXPECT_LT((he.ee_T_cam.matrix() - X.matrix()).norm(), 1e-12);
  EXPECT_TRUE(fs::exists(*root_ / "he" / "samples.csv"));
}

TEST_F(CliHandEye, TheSameInputsGiveTheSameFilesWhateverTheConsoleUnits) {
  const CliRun a = cli("handeye " + q(sim()) + " -o " + q(*root_ / "a"));
  ASSERT_EQ(a.code, 0) << a.output;
  const CliRun b = cli("handeye " + q(sim()) + " -o " + q(*root_ / "b") + " --mm --deg");
  ASSERT_EQ(b.code, 0) << b.output;
  // The console: metres and radians by default, mm and deg with --mm --deg, named in the headers
  // (the wide samples table puts its units on a line of their own: no [mm] or [deg] anywhere in SI).
  for (const char* h : {"consistency_rms [m]", "sigma x,y,z", " m / ", " rad RMS"})
    EXPECT_NE(a.output.find(h), std::string::npos) << h << "\n" << a.output;
  EXPECT_EQ(a.output.find("[mm]"), std::string::npos) << a.output;
  EXPECT_EQ(a.output.find("[deg]"), std::string::npos) << a.output;
  for (const char* h : {"consistency_rms [mm]", "sigma x,y,z", " mm / ", " deg RMS"})
    EXPECT_NE(b.output.find(h), std::string::npos) << h << "\n" << b.output;
  EXPECT_EQ(b.output.find("[m]"), std::string::npos) << b.output;
  EXPECT_EQ(b.output.find("[rad]"), std::string::npos) << b.output;
  // samples.csv keeps mm and deg (docs/formats/hand_eye.md).
  EXPECT_NE(test::readFile(*root_ / "a" / "samples.csv").find("pose correction [mm]"), std::string::npos);
  for (const char* f : {"hand_eye.yaml", "hand_eye.json", "samples.csv"}) {
    EXPECT_EQ(test::readFile(*root_ / "a" / f), test::readFile(*root_ / "b" / f)) << f << ": byte for byte";
  }
  EXPECT_EQ(readJson(*root_ / "a" / "hand_eye.json"), readJson(*root_ / "b" / "hand_eye.json"));
}

TEST_F(CliHandEye, ADatasetOfPosesOnlyNeedsNoRobotAndTheJointCommandsSaySo) {
  // Rewrite the dataset with tool poses only, in mm and as position + quaternion for one sample.
  Dataset ds = loadDataset(sim());
  const fs::path only = *root_ / "poses_only";
  fs::create_directories(only);
  for (const char* f : {"camera.yaml", "map.yaml"}) fs::copy_file(sim() / f, only / f);
  fs::create_directory_symlink(fs::absolute(sim() / "images"), only / "images");
  ds.folder = only;
  ds.robot_file.clear();
  ds.truth_file.clear();
  ds.pose_length_units = "mm";
  for (auto& s : ds.samples) s.q.clear(), s.q_true.reset();
  saveDataset(ds, Overwrite::kRefuse);
  const CliRun he = cli("handeye " + q(only) + " -o " + q(*root_ / "he_only"));
  ASSERT_EQ(he.code, 0) << he.output;
  const CliRun id = cli("identify " + q(only) + " -o " + q(*root_ / "id_only"));
  EXPECT_EQ(id.code, 2) << id.output;
  EXPECT_NE(id.output.find("no field 'robot'"), std::string::npos) << id.output;
  EXPECT_FALSE(fs::exists(*root_ / "id_only" / "identification.yaml"));
}

TEST_F(CliHandEye, BadToolPosesAreRefusedNamingTheFileTheSampleAndTheField) {
  const fs::path bad = *root_ / "bad";
  fs::create_directories(bad);
  const auto write = [&](const std::string& sample_fields) {
    std::ofstream(bad / "dataset.yaml") << "format: armcal.dataset\nformat_version: 1\ncamera: camera.yaml\n"
                                           "map: map.yaml\nsamples:\n  - name: s0\n    image: a.png\n"
                                        << sample_fields;
  };
  write("    tool_position: [0.1, 0.2, 0.3]\n    tool_quaternion: [0, 0, 0.5, 0.5]\n");
  CliRun r = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sample 's0': field 'tool_quaternion': expected a unit quaternion"), std::string::npos)
      << r.output;
  write("    tool_position: [0.1, 0.2, 0.3]\n    tool_rpy: [0, 0, 1]\n    tool_rotation_vector: [0, 0, 1]\n");
  r = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("exactly one of"), std::string::npos) << r.output;
  write("    tool_rpy: [0, 0, 1]\n");
  r = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no 'tool_position'"), std::string::npos) << r.output;
  write("    q: [0, 0, 0, 0, 0]\n");  // joints only, and no robot
  r = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("field 'robot' is required"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bad / "out" / "hand_eye.yaml"));
  // Numbers that are no position: NaN, infinite, or beyond any robot's reach (1 km).
  for (const char* position : {"[.nan, 0.2, 0.3]", "[0.1, .inf, 0.3]", "[1e300, 0.2, 0.3]"}) {
    write(std::string("    tool_position: ") + position + "\n    tool_rpy: [0, 0, 1]\n");
    r = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
    EXPECT_EQ(r.code, 2) << position << ": " << r.output;
    EXPECT_NE(r.output.find("sample 's0': field 'tool_position"), std::string::npos) << position << ": " << r.output;
  }
  EXPECT_NE(r.output.find("expected a tool position within 1 km of the robot base"), std::string::npos) << r.output;
  write("    base_T_tool: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 2e6, 0, 0, 0, 1]\n");
  r = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("field 'base_T_tool': expected a tool position within 1 km"), std::string::npos) << r.output;
  write("    tool_position: [0.1, 0.2, 0.3]\n    tool_rpy: [0, .nan, 1]\n");
  r = cli("handeye " + q(bad) + " -o " + q(bad / "out"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sample 's0': field 'tool_rpy[1]': expected a finite number"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bad / "out" / "hand_eye.yaml"));
}

// Writes beyond 8 blocks of 512 bytes fail as on a full disk: the command fails naming the problem,
// leaves none of its files (they are one output set), and the same command then runs.
TEST_F(CliHandEye, OnAFullDiskNoFileIsLeftAndTheRerunWorks) {
  const fs::path out = *root_ / "full";
  const std::string args = "handeye " + q(sim()) + " -o " + q(out);
  const CliRun r = test::runArmcalCli(args, "trap '' XFSZ; ulimit -f 8;");
  EXPECT_NE(r.code, 0) << r.output;
  for (const char* raw : {"std::", "basic_filebuf", "filesystem error", "[json.exception", "yaml-cpp", "terminate"})
    EXPECT_EQ(r.output.find(raw), std::string::npos) << raw << " reached the user:\n" << r.output;
  std::vector<std::string> left;
  if (fs::exists(out))
    for (const auto& e : fs::directory_iterator(out)) left.push_back(e.path().filename().string());
  EXPECT_TRUE(left.empty()) << left.size() << " files left, e.g. " << (left.empty() ? "" : left.front());
  const CliRun again = cli(args);
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_GT(fs::file_size(out / "hand_eye.json"), 4096u) << "the limit above must cut a file of the set";
}

}  // namespace
}  // namespace armcal
