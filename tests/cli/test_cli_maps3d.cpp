// `armcal estimate`, `armcal track` and `armcal run` with a 3-D map (a box on the floor: markers on
// the floor, the box's top and two of its sides) on a simulated study: the simulator renders the
// sheets as a scene (renderPlanarScene), the truth is the rendered true joint angles.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/calibration/simulation_scene.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/core/units.hpp"
#include "estimation/estimation_study.hpp"
#include "support/cli_run.hpp"
#include "support/marker_scenes.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;
using armcal::units::kRadPerDeg;
using test::CliRun;
CliRun cli(const std::string& args) { return test::runArmcalCli(args); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// One study per process (ctest runs each TEST in its own process): the paper camera at 0.4 scale,
// 14 random calibration configurations + 6 held-out, the box on the floor where the flat map lies.
class CliMaps3d : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / ("CliMaps3d." + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    study_ = new test::Study(test::makeStudy(14, 21, test::scaledPaperCamera(0.4), 0, 6, test::boxOnFloorMap()));
    writeSimulatedDataset(*root_ / "sim", study_->options, study_->plan, Overwrite::kRefuse, {});
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*root_, ec);
    delete study_;
    delete root_;
  }
  static fs::path sim() { return *root_ / "sim"; }
  static std::string setupArgs() {
    return "--robot " + q(sim() / "robot_true.yaml") + " --camera " + q(sim() / "camera.yaml") + " --map " +
           q(sim() / "map.yaml") + " --hand-eye " + q(sim() / "truth.yaml");
  }
  static fs::path* root_;
  static test::Study* study_;
};
fs::path* CliMaps3d::root_ = nullptr;
test::Study* CliMaps3d::study_ = nullptr;

TEST_F(CliMaps3d, TheImagesShowSeveralSheets) {
  // The dataset's map file is the 3-D map (format version 2), and most images hold corners of two
  // or more planes, so what follows exercises non-coplanar map points.
  const MarkerMap map = loadMarkerMap(sim() / "map.yaml");
  ASSERT_EQ(map.sheets.size(), 3u);
  EXPECT_NE(readTextFile(sim() / "map.yaml").find("format_version: 2"), std::string::npos);
  const Dataset ds = loadDataset(sim());
  int multi = 0;
  for (const auto& s : ds.samples) {
    const MapObservation obs = observeMap(readGrayImage(ds.resolve(s.image)), map, study_->options.camera);
    std::set<int> sheets;
    for (int id : obs.marker_ids) sheets.insert(map.markers[static_cast<std::size_t>(map.indexOf(id))].sheet);
    multi += sheets.size() >= 2;
  }
  EXPECT_GE(multi, static_cast<int>(ds.samples.size()) * 3 / 4);
}

// estimate --dataset with the true arm and mount: every joint within 4 sigma of the rendered truth
// (the reported sigma is honest), none beyond 0.3 deg and the RMS over all joints below 0.06 deg
// (measured 0.042 deg; the flat-map test, tests/cli/test_cli_estimate.cpp, holds 0.1 deg on 6
// samples of paper_a's 8 cm markers; here some views see only 4 of the 5 cm markers).
TEST_F(CliMaps3d, EstimateMatchesTheRenderedTruth) {
  const fs::path dir = test::scratchDir("maps3d_estimate");
  const CliRun r = cli("estimate --dataset " + q(sim()) + " --robot " + q(sim() / "robot_true.yaml") + " --hand-eye " +
                       q(sim() / "truth.yaml") + " --json " + q(dir / "est.json") + " --force");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "est.json"));
  ASSERT_EQ(j["estimates"].size(), study_->plan.samples.size());
  double sum2 = 0;
  int n = 0;
  for (std::size_t k = 0; k < j["estimates"].size(); ++k) {
    const auto& e = j["estimates"][k];
    ASSERT_EQ(e["status"], "ok") << k << " " << e["message"];
    for (int i = 0; i < 5; ++i) {
      const double err = e["q"][i].get<double>() - study_->plan.samples[k].q_true[i];
      const double sigma = e["sigma"][i].get<double>();
      EXPECT_LT(std::abs(err), 0.3 * kRadPerDeg) << "sample " << k << " joint " << i + 1;
      EXPECT_LT(std::abs(err), 4 * sigma + 1e-5) << "sample " << k << " joint " << i + 1;
      sum2 += err * err;
      ++n;
    }
  }
  std::cout << "estimate (3-D map) vs truth: RMS " << std::sqrt(sum2 / n) / kRadPerDeg << " deg over " << n << "\n";
  EXPECT_LT(std::sqrt(sum2 / n), 0.06 * kRadPerDeg);
}

// track over a folder of frames of a smooth motion rendered here (12 frames from the first
// sample's configuration, every joint moving 2-4 deg toward the middle of its range), with the arm's joint feed beside them (the
// quantised true angles): the first frame's solution is the one nearest to its reading, the next
// ones follow the motion. Every frame within 0.2 deg of the rendered truth (as for the flat map).
TEST_F(CliMaps3d, TrackFollowsTheRenderedTruth) {
  const fs::path dir = test::scratchDir("maps3d_track");
  fs::create_directories(dir / "frames");
  const SimulationScene scene(study_->options.map);
  const Eigen::VectorXd q0 = study_->plan.samples[0].q_true;
  // Every joint moves toward the middle of its range (the sample may sit near a limit, and the
  // estimator prefers solutions inside the limits).
  Eigen::VectorXd step(5);
  step << 3, 2, 2, 3, 4;
  for (int i = 0; i < 5; ++i) step[i] *= (q0[i] > 0 ? -1 : 1) * kRadPerDeg / 11;
  std::vector<Eigen::VectorXd> truth;
  std::ofstream feed(dir / "joints.txt");
  feed << "# format: armcal.joint_feed 1\n# units: rad\n# joints: 5\n";
  feed.precision(17);
  for (int k = 0; k < 12; ++k) {
    truth.push_back(q0 + k * step);
    RenderOptions ro = study_->options.render;
    ro.noise_seed = 900 + static_cast<std::uint64_t>(k);
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", k);
    writeImage(dir / "frames" / name,
               scene.render(study_->options.camera, camTMapAt(study_->truth_setup, truth.back()), ro),
               Overwrite::kAllow);
    feed << k / 23.0;
    const Eigen::VectorXd reading = quantiseJoints(truth.back(), study_->options.joint_quantum);
    for (Eigen::Index i = 0; i < reading.size(); ++i) feed << " " << reading[i];
    feed << "\n";
  }
  feed.close();
  const CliRun r = cli("track " + setupArgs() + " " + q(dir / "frames") + " --joints " +
                       q("lines:" + (dir / "joints.txt").string()) + " -o " + q(dir / "j.csv") + " --json " +
                       q(dir / "track.json") + " --force");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "track.json"));
  ASSERT_EQ(j["estimates"].size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto& e = j["estimates"][k];
    ASSERT_EQ(e["status"], "ok") << k << " " << e["message"];
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(e["q"][i].get<double>(), truth[k][i], 0.2 * kRadPerDeg) << k << " " << i;
  }
}

// run with a config whose map is the 3-D map file: every stage completes; the identified model's
// joint estimates (estimate stage, the files `armcal estimate --dataset` writes) match the truth as
// well as the readings do (their error is the 0.293 deg quantisation, sigma 0.085 deg): RMS within
// 1.25x the readings' (measured 0.079 vs 0.088 deg), no joint beyond 0.5 deg (the quantisation's
// half step is 0.147 deg, the model identified from 14 samples adds its own error).
TEST_F(CliMaps3d, RunWithA3dMapFileMatchesTheTruth) {
  const fs::path dir = test::scratchDir("maps3d_run");
  fs::copy_file(sim() / "map.yaml", dir / "box.yaml", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "run.yaml") << "format: armcal.run_config\nformat_version: 1\nname: box3d\ncamera:\n  file: "
                                  << (sim() / "camera.yaml").string() << "\nmap: box.yaml\ndataset: " << sim().string()
                                  << "\n";
  const CliRun r = cli("run " + q(dir / "run.yaml") + " -o " + q(dir / "out") + " --force");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "report.html"));
  const nlohmann::json est =
      nlohmann::json::parse(readTextFile(dir / "out" / "stages" / "estimate" / "estimates.json"));
  ASSERT_EQ(est["estimates"].size(), study_->plan.samples.size());
  double sum2_est = 0, sum2_read = 0;
  int n = 0;
  for (std::size_t k = 0; k < est["estimates"].size(); ++k) {
    const auto& e = est["estimates"][k];
    ASSERT_EQ(e["status"], "ok") << k << " " << e["message"];
    for (int i = 0; i < 5; ++i) {
      const double t = study_->plan.samples[k].q_true[i];
      const double err = e["q"][i].get<double>() - t;
      EXPECT_LT(std::abs(err), 0.5 * kRadPerDeg) << "sample " << k << " joint " << i + 1;
      sum2_est += err * err;
      sum2_read += std::pow(study_->plan.samples[k].q_read[i] - t, 2);
      ++n;
    }
  }
  const double rms_est = std::sqrt(sum2_est / n), rms_read = std::sqrt(sum2_read / n);
  std::cout << "run (3-D map): estimate vs truth RMS " << rms_est / kRadPerDeg << " deg, readings "
            << rms_read / kRadPerDeg << " deg\n";
  EXPECT_LT(rms_est, 1.25 * rms_read);
  // The poses stage used the 3-D map: every sample has a map pose.
  EXPECT_NE(r.output.find(std::to_string(study_->plan.samples.size()) + " of " +
                          std::to_string(study_->plan.samples.size()) + " samples with a map pose"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace armcal
