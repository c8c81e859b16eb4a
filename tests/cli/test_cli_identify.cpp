// `armcal simulate` → `armcal identify` end to end (rendered images, the project's detector, the
// solver) against the simulated truth, `armcal plan-poses`, and the bad-input paths.
// The dataset is simulated once per run (inside one TEST), never reused across runs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "support/cli_run.hpp"
#include "support/marker_scenes.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;

using ::armcal::test::CliRun;
CliRun armcal(const std::string& args) { return ::armcal::test::runArmcalCli(args); }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// A copy of a dataset folder (images included) to break without touching the original.
fs::path copyDataset(const fs::path& from, const std::string& name) {
  const fs::path to = fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / ("CliIdentify." + name);
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  fs::remove_all(to / "out");
  return to;
}

// ctest runs every TEST in its own process, so the dataset is simulated once inside one TEST and
// each check below is a step of it (a suite-level fixture would be rebuilt — or raced — per test).
fs::path* dir_ = nullptr;
CliRun* simulate_ = nullptr;

void simulateThenIdentifyMeetsTheTargets() {
  ASSERT_EQ(simulate_->code, 0) << simulate_->output;
  EXPECT_NE(simulate_->output.find("quantisation floor"), std::string::npos);
  const fs::path out = *dir_ / "out";
  const CliRun r = armcal("identify " + q(*dir_) + " -o " + q(out));
  ASSERT_EQ(r.code, 0) << r.output;
  std::cout << r.output.substr(r.output.find("Identified parameters")) << "\n";
  const nlohmann::json j = nlohmann::json::parse(armcal::readTextFile(out / "identification.json"));
  EXPECT_EQ(j["format"], "armcal.identification");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["hand_eye"].size(), 7u);

  // Held-out camera position: calibrated ≤ 1.25 × the quantisation floor and ≥ 4× below nominal.
  const auto& v = j["validation"];
  ASSERT_EQ(v["reference"], "truth");
  const double floor = v["true_model"]["position_mean_m"];
  const double cal = v["calibrated"]["position_mean_m"];
  const double nom = v["nominal"]["position_mean_m"];
  const armcal::SimulationTruth truth = armcal::loadSimulationTruth(*dir_ / "truth.yaml");
  EXPECT_NEAR(floor, truth.floor_mean_m, 1e-9);  // the simulator's floor is the same quantity
  EXPECT_LE(cal, 1.25 * floor) << "calibrated " << cal * 1e3 << " mm, floor " << floor * 1e3 << " mm";
  EXPECT_GE(nom, 4 * cal) << "nominal " << nom * 1e3 << " mm";

  // Every parameter the identifiability analysis calls identified to the target (3σ ≤ 0.2 mm /
  // 0.05°) within 0.2 mm / 0.05° of the truth expressed with the unidentifiable ones at nominal —
  // and, for those no unidentifiable one is absorbed into, of the raw truth of robot_true.yaml;
  // every estimate within 4σ of it (σ honest); the weak ones tied to a named weak combination.
  const armcal::RobotModel true_arm = armcal::loadRobotModel(*dir_ / "robot_true.yaml");
  std::map<std::string, double> raw;
  for (int i = 0; i < true_arm.dof(); ++i) {
    const auto& jt = true_arm.joints[i];
    raw[jt.name + ".theta_offset"] = jt.theta_offset;
    raw[jt.name + ".a"] = jt.a;
    raw[jt.name + ".alpha"] = jt.alpha;
  }
  std::vector<std::string> unidentifiable;
  int within = 0, estimated = 0;
  const auto& weak = j["weak_directions"];
  for (const auto& p : j["parameters"]) {
    const std::string name = p["name"];
    if (!p["estimated"].get<bool>()) {
      unidentifiable.push_back(name);
      EXPECT_FALSE(p["absorbed_into"].get<std::string>().empty()) << name;
      continue;
    }
    ++estimated;
    ASSERT_TRUE(p.contains("truth_identifiable")) << name;
    const double err = p["estimate"].get<double>() - p["truth_identifiable"].get<double>();
    const double sigma = p["sigma"], target = p["target"];
    EXPECT_DOUBLE_EQ(target, p["unit"] == "m" ? 0.2e-3 : 0.05 * M_PI / 180) << name;
    EXPECT_LT(std::abs(err), 4 * sigma) << name << " error " << err << " sigma " << sigma;
    if (p["within_target"].get<bool>()) {
      ++within;
      EXPECT_LE(3 * sigma, target) << name;
      EXPECT_LE(std::abs(err), target) << name << " error " << err << " sigma " << sigma;
      const bool is_pose = name.rfind("ee_T_cam", 0) == 0 || name.rfind("base_T_map", 0) == 0;
      if (raw.count(name) && !is_pose) {
        EXPECT_NEAR(p["estimate"].get<double>(), raw[name], target) << name << " vs robot_true.yaml";
      }
    } else {
      const int w = p["weak_direction"];
      ASSERT_GE(w, 0) << name;
      ASSERT_LT(w, static_cast<int>(weak.size())) << name;
    }
  }
  EXPECT_EQ(estimated, 24);
  EXPECT_GE(within, 10);
  ASSERT_FALSE(weak.empty());
  const std::string weakest = weak[0]["description"];
  EXPECT_NE(weakest.find("ee_T_cam.z"), std::string::npos) << weakest;
  EXPECT_NE(weakest.find("base_T_map.z"), std::string::npos) << weakest;
  const std::vector<std::string> expect = {"q1.theta_offset", "q1.b", "q3.b", "q4.b",
                                           "q5.theta_offset", "q5.b", "q5.a", "q5.alpha"};
  EXPECT_EQ(unidentifiable, expect);
  // The covariance estimate reads: identification.yaml (format version 2) carries it.
  const armcal::HandEye he = armcal::loadHandEye(out / "identification.yaml");
  ASSERT_EQ(he.model_covariance.parameters.size(), 24u);
  EXPECT_EQ(he.model_covariance.covariance.rows(), 24);
  for (std::size_t k = 0; k < 24; ++k) {
    for (const auto& p : j["parameters"]) {
      if (p["name"] != he.model_covariance.parameters[k]) continue;
      EXPECT_NEAR(std::sqrt(he.model_covariance.covariance(k, k)), p["sigma"].get<double>(),
                  0.02 * p["sigma"].get<double>())
          << p["name"];
    }
  }

  // The calibrated robot is written in the input's format and units (the paper's cm / deg).
  const std::string robot_text = armcal::readTextFile(out / "robot_calibrated.yaml");
  EXPECT_NE(robot_text.find("cm"), std::string::npos);
  const armcal::RobotModel calibrated = armcal::loadRobotModel(out / "robot_calibrated.yaml");
  EXPECT_EQ(calibrated.file_units.length, "cm");
  EXPECT_TRUE(fs::exists(out / "identification.yaml"));
  EXPECT_TRUE(fs::exists(out / "parameters.csv"));
  EXPECT_TRUE(fs::exists(out / "validation.csv"));

  // Outputs are never overwritten without --force.
  const CliRun again = armcal("identify " + q(*dir_) + " -o " + q(out) + " --folds 0");
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("exists"), std::string::npos) << again.output;
}

// --refine-intrinsics, --fix and --loss cauchy through the CLI: intrinsics perturbed in the
// dataset's camera file come back near the truth, a fixed parameter keeps its value.
void refineIntrinsicsFixAndCauchyLoss() {
  ASSERT_EQ(simulate_->code, 0) << simulate_->output;
  const fs::path ds = copyDataset(*dir_, "intrinsics");
  const armcal::CameraModel truth = armcal::loadCamera(ds / "camera.yaml");
  armcal::CameraModel off = truth;
  off.fx *= 1.004;
  off.fy *= 0.996;
  off.cx += 15;
  off.cy -= 15;
  armcal::saveCamera(ds / "camera.yaml", off, {}, armcal::Overwrite::kAllow);
  const CliRun r = armcal("identify " + q(ds) + " -o " + q(ds / "out") +
                          " --refine-intrinsics --fix q2.alpha --loss cauchy --folds 0");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(armcal::readTextFile(ds / "out" / "identification.json"));
  std::map<std::string, nlohmann::json> by;
  for (const auto& p : j["parameters"]) by[p["name"]] = p;
  const double want[4] = {truth.fx, truth.fy, truth.cx, truth.cy}, start[4] = {off.fx, off.fy, off.cx, off.cy};
  const char* name[4] = {"fx", "fy", "cx", "cy"};
  for (int k = 0; k < 4; ++k) {
    const auto& p = by[name[k]];
    ASSERT_TRUE(p["estimated"].get<bool>()) << name[k];
    const double err = p["estimate"].get<double>() - want[k];
    EXPECT_LT(std::abs(err), 4 * p["sigma"].get<double>()) << name[k];
    EXPECT_LT(std::abs(err), 0.3 * std::abs(start[k] - want[k])) << name[k] << " error " << err;
  }
  EXPECT_FALSE(by["q2.alpha"]["estimated"].get<bool>());
  EXPECT_EQ(by["q2.alpha"]["reason"], "fixed by user");
  EXPECT_EQ(by["q2.alpha"]["estimate"].get<double>(), by["q2.alpha"]["start"].get<double>());
  const armcal::RobotModel cal = armcal::loadRobotModel(ds / "out" / "robot_calibrated.yaml");
  const armcal::RobotModel nom = armcal::loadRobotModel(ds / "robot.yaml");
  EXPECT_NEAR(cal.joints[1].alpha, nom.joints[1].alpha, 1e-12);
  // The covariance covers the intrinsics too (28 − 1 fixed = 27 parameters).
  EXPECT_EQ(j["model_covariance"]["parameters"].size(), 27u);
  // The refined camera is written beside the model (estimate must use it with this model).
  ASSERT_TRUE(fs::exists(ds / "out" / "camera_refined.yaml")) << r.output;
  const armcal::CameraModel refined = armcal::loadCamera(ds / "out" / "camera_refined.yaml");
  EXPECT_NEAR(refined.fx, by["fx"]["estimate"].get<double>(), 1e-6);
  EXPECT_NEAR(refined.cy, by["cy"]["estimate"].get<double>(), 1e-6);
  EXPECT_EQ(refined.width, truth.width);
}

void nonConvergenceExitsFiveAndWritesNothing() {
  ASSERT_EQ(simulate_->code, 0) << simulate_->output;
  const fs::path out = *dir_ / "no_convergence";
  fs::remove_all(out);
  const CliRun r = armcal("identify " + q(*dir_) + " -o " + q(out) + " --max-iterations 1 --folds 0");
  EXPECT_EQ(r.code, 5) << r.output;
  EXPECT_NE(r.output.find("did not converge"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "identification.json"));
  EXPECT_FALSE(fs::exists(out / "robot_calibrated.yaml"));
}

void imageWithoutTheMapIsSkippedAndListed() {
  ASSERT_EQ(simulate_->code, 0) << simulate_->output;
  const fs::path ds = copyDataset(*dir_, "skip");
  const cv::Mat blank(992, 1215, CV_8UC1, cv::Scalar(128));
  ASSERT_TRUE(cv::imwrite((ds / "images/s005.png").string(), blank));
  const CliRun r = armcal("identify " + q(ds) + " -o " + q(ds / "out") + " --folds 0");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Skipped samples"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("s005"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no map marker in view"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("39 calibration samples"), std::string::npos) << r.output;
}

void tooFewSamplesAndJointMismatchAreClearErrors() {
  ASSERT_EQ(simulate_->code, 0) << simulate_->output;
  {
    const fs::path ds = copyDataset(*dir_, "few");
    armcal::Dataset d = armcal::loadDataset(ds);
    d.samples.resize(6);
    armcal::saveDataset(d, armcal::Overwrite::kAllow);
    const CliRun r = armcal("identify " + q(ds) + " -o " + q(ds / "out"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("too few samples: 6 given, at least 11 needed"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(ds / "out" / "identification.json"));
  }
  {
    const fs::path ds = copyDataset(*dir_, "mismatch");
    armcal::Dataset d = armcal::loadDataset(ds);
    d.samples[3].q.pop_back();
    armcal::saveDataset(d, armcal::Overwrite::kAllow);
    const CliRun r = armcal("identify " + q(ds) + " -o " + q(ds / "out"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("dataset.yaml: sample 's003': expected 5 joint values"), std::string::npos) << r.output;
  }
}

TEST(CliIdentify, SimulateIdentifyAndBadInputs) {
  fs::path dir = fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / "CliIdentify.dataset";
  fs::remove_all(dir);
  // Half-size paper camera (same 18° x 15° field of view) keeps the renders test-sized.
  CliRun sim = armcal(
      "simulate --robot phantomx_reactor --camera-preset paper --camera-scale 0.5 "
      "--map-preset paper_a --poses 40 --held-out 20 --seed 3 -o " +
      q(dir));
  dir_ = &dir;
  simulate_ = &sim;
  ASSERT_EQ(sim.code, 0) << sim.output;
  {
    SCOPED_TRACE("simulate -> identify meets the targets");
    simulateThenIdentifyMeetsTheTargets();
  }
  {
    SCOPED_TRACE("--refine-intrinsics, --fix, --loss cauchy");
    refineIntrinsicsFixAndCauchyLoss();
  }
  {
    SCOPED_TRACE("non-convergence exits 5 and writes nothing");
    nonConvergenceExitsFiveAndWritesNothing();
  }
  {
    SCOPED_TRACE("an image without the map is skipped and listed");
    imageWithoutTheMapIsSkippedAndListed();
  }
  {
    SCOPED_TRACE("too few samples, joint vector length mismatch");
    tooFewSamplesAndJointMismatchAreClearErrors();
  }
}

// The same study with a 3-D map (a box on the floor: markers on the floor, the box's top and two
// sides): `simulate` renders the sheets as a scene, `identify` fits corners of several planes and
// must meet exactly the flat map's targets against the truth files (held-out camera position within
// 1.25x the quantisation floor, every estimate within 4 sigma of the identifiable truth, the
// identified-to-target ones within 0.2 mm / 0.05 deg).
TEST(CliIdentify, SimulateWithA3dMapIdentifiesAsWellAsWithAFlatMap) {
  fs::path dir = fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / "CliIdentify.dataset3d";
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  const fs::path map_file = dir.parent_path() / "CliIdentify.box_on_floor.yaml";
  const armcal::MarkerMap box = armcal::test::boxOnFloorMap();
  armcal::saveMarkerMap(map_file, box, armcal::Overwrite::kAllow);
  CliRun sim = armcal("simulate --robot phantomx_reactor --camera-preset paper --camera-scale 0.5 --map " +
                      q(map_file) + " --poses 40 --held-out 20 --seed 3 -o " + q(dir));
  dir_ = &dir;
  simulate_ = &sim;
  ASSERT_EQ(sim.code, 0) << sim.output;
  // The images really are of a 3-D map: most show markers of two or more sheets (corners that are
  // not coplanar), detected with the map.
  const armcal::Dataset ds = armcal::loadDataset(dir);
  const armcal::CameraModel cam = armcal::loadCamera(dir / "camera.yaml");
  int multi_sheet = 0;
  for (std::size_t i = 0; i < ds.samples.size(); i += 6) {
    const armcal::MapObservation obs =
        armcal::observeMap(armcal::readGrayImage(ds.resolve(ds.samples[i].image)), box, cam);
    std::set<int> sheets;
    for (int id : obs.marker_ids) sheets.insert(box.markers[static_cast<std::size_t>(box.indexOf(id))].sheet);
    multi_sheet += sheets.size() >= 2;
  }
  EXPECT_GE(multi_sheet, 7) << "of 10 images checked";
  SCOPED_TRACE("simulate (3-D map) -> identify meets the flat map's targets");
  simulateThenIdentifyMeetsTheTargets();
}

// The same study with a ChArUco board as the target (issue 15 §3): `simulate --target` renders the
// board where the map would lie, `identify` detects its corners (one residual group per corner, not
// per marker) and must meet exactly the map's targets against the truth files.
TEST(CliIdentify, SimulateWithABoardIdentifiesAsWellAsWithAMap) {
  fs::path dir = fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / "CliIdentify.dataset_charuco";
  fs::remove_all(dir);
  CliRun sim = armcal(
      "simulate --robot phantomx_reactor --camera-preset paper --camera-scale 0.5 "
      "--target charuco:squares_x=7,squares_y=5,square=0.04,marker=0.03,dictionary=DICT_5X5_100 "
      "--poses 40 --held-out 20 --seed 3 -o " +
      q(dir));
  dir_ = &dir;
  simulate_ = &sim;
  ASSERT_EQ(sim.code, 0) << sim.output;
  const armcal::Dataset ds = armcal::loadDataset(dir);
  ASSERT_TRUE(ds.target.has_value());
  EXPECT_TRUE(ds.map_file.empty());
  {
    SCOPED_TRACE("simulate (ChArUco board) -> identify meets the map's targets");
    simulateThenIdentifyMeetsTheTargets();
  }
  // The fit took the board's corners: at most its 6 x 4 inner corners per sample, at least 6.
  const nlohmann::json j = nlohmann::json::parse(armcal::readTextFile(dir / "out" / "identification.json"));
  EXPECT_EQ(j["samples_fitted"], 40);
  const int corners = j["residual_count"].get<int>() / 2;
  EXPECT_LE(corners, 40 * 24);
  EXPECT_GE(corners, 40 * 6);
}

TEST(CliPlanPoses, ChoosesConfigurationsBetterThanRandom) {
  const auto dir = armcal::test::scratchDir("plan");
  const CliRun r = armcal("plan-poses --camera-preset paper --map-preset paper_a --poses 15 --candidates 150 -o " +
                          q(dir / "plan.csv"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto samples = armcal::loadJointCsv(dir / "plan.csv", "deg");
  EXPECT_EQ(samples.size(), 15u);
  EXPECT_EQ(samples[0].q.size(), 5u);
  for (const auto& s : samples)
    for (double v : s.q) EXPECT_LE(std::abs(v), 150 * M_PI / 180 + 1e-9);
  EXPECT_NE(r.output.find("chosen (greedy + exchange)"), std::string::npos) << r.output;
  // Progress on stderr (merged here; a line every tenth, 22 steps, when not a terminal): the
  // candidates drawn, then the choice to its last step (150 Jacobians + 15 greedy choices + 4
  // exchange passes of 15).
  EXPECT_NE(r.output.find("plan-poses: candidates that see the map [150/150] "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("plan-poses: choose [22/225] Jacobian of candidate 22 of 150\n"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("plan-poses: choose [225/225] "), std::string::npos) << r.output;
  const CliRun again = armcal("plan-poses --camera-preset paper --map-preset paper_a --poses 15 --candidates 150 -o " +
                              q(dir / "plan.csv"));
  EXPECT_EQ(again.code, 2) << again.output;
  const CliRun bad = armcal("plan-poses --camera-preset paper --map-preset paper_z -o " + q(dir / "x.csv"));
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("unknown map preset 'paper_z'"), std::string::npos) << bad.output;
}

}  // namespace
