// `armcal capture` end to end on the simulated Reactor (issue 13 §5): the rig (servos on a pty, a
// GigE camera on 127.0.0.1 rendering the map from a true arm) serves the poses of an `armcal
// simulate` study to `capture` (planned mode); `sim-rig truth`, `identify` and `estimate` then
// reach the same targets on the captured dataset as on the simulated one: held-out camera
// position within 1.25× the quantisation floor; joints from images with honest σ (truth within 3σ
// for ≥ 99 %). The 0.05° RMS joints target is printed, not asserted: at the half-size camera this
// test renders it is decided by a few weak held-out poses (docs/capture.md).
// On the way: nothing moves without --move, a servo fault mid-capture stops it with exit code 6
// naming the servo and keeps the samples, and --resume finishes it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "armcal/calibration/dataset.hpp"
#include "armcal/capture/simulated_rig.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/core/units.hpp"
#include "estimation/estimation_study.hpp"
#include "support/cli_run.hpp"
#include "support/console_width.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using ::armcal::test::CliRun;

using armcal::units::kRadPerDeg;

CliRun armcal(const std::string& args) { return ::armcal::test::runArmcalCli(args); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

struct Accuracy {
  double calibrated_m = 0, floor_m = 0, nominal_m = 0;  // held-out camera position errors
  double joints_rms_deg = 0;                            // held-out joints from images vs truth
  double z_rms = 0;                                     // RMS of (estimate - truth) / sigma
  std::size_t held_out = 0, joints = 0, inside_3sigma = 0;
};

/// identify + estimate on a dataset with truth; the numbers the targets are about.
Accuracy identifyAndEstimate(const fs::path& ds) {
  Accuracy a;
  const fs::path out = ds / "calibrated";
  const CliRun id = armcal("identify " + q(ds) + " -o " + q(out) + " --folds 0");
  EXPECT_EQ(id.code, 0) << id.output;
  if (id.code != 0) return a;
  const nlohmann::json j = nlohmann::json::parse(armcal::readTextFile(out / "identification.json"));
  const auto& v = j["validation"];
  EXPECT_EQ(v["reference"], "truth");
  a.floor_m = v["true_model"]["position_mean_m"];
  a.calibrated_m = v["calibrated"]["position_mean_m"];
  a.nominal_m = v["nominal"]["position_mean_m"];
  const CliRun est = armcal("estimate --dataset " + q(ds) + " --robot " + q(out / "robot_calibrated.yaml") +
                            " --hand-eye " + q(out / "identification.yaml") + " --json " + q(ds / "est.json"));
  EXPECT_EQ(est.code, 0) << est.output;
  if (est.code != 0) return a;
  const armcal::Dataset d = armcal::loadDataset(ds);
  std::set<std::string> held;
  for (std::size_t i : d.heldOutIndices()) held.insert(d.samples[i].name);
  const nlohmann::json e = nlohmann::json::parse(armcal::readTextFile(ds / "est.json"));
  double se = 0, sz = 0;
  std::size_t n = 0;
  for (const auto& s : e["estimates"]) {
    if (!held.count(s["name"].get<std::string>())) continue;
    EXPECT_EQ(s["status"], "ok") << s["name"] << ": " << s["message"];
    if (s["status"] != "ok") continue;
    for (std::size_t k = 0; k < s["minus_truth"].size(); ++k) {
      const double d = s["minus_truth"][k].get<double>(), sigma = s["sigma"][k].get<double>();
      se += d * d;
      sz += d * d / (sigma * sigma);
      a.inside_3sigma += std::abs(d) <= 3 * sigma;
      ++n;
    }
    ++a.held_out;
  }
  a.joints_rms_deg = n ? std::sqrt(se / static_cast<double>(n)) / kRadPerDeg : 1e9;
  a.z_rms = n ? std::sqrt(sz / static_cast<double>(n)) : 1e9;
  a.joints = n;
  return a;
}

void expectTargets(const Accuracy& a, const std::string& what) {
  std::printf(
      "%s: held-out camera position calibrated %.4f mm, floor %.4f mm (%.3fx), nominal %.3f mm; "
      "joints from images %.4f deg RMS over %zu held-out samples, error/sigma RMS %.2f, truth within 3 sigma "
      "%zu/%zu\n",
      what.c_str(), a.calibrated_m * 1e3, a.floor_m * 1e3, a.calibrated_m / a.floor_m, a.nominal_m * 1e3,
      a.joints_rms_deg, a.held_out, a.z_rms, a.inside_3sigma, a.joints);
  EXPECT_LE(a.calibrated_m, 1.25 * a.floor_m) << what;
  EXPECT_GE(a.nominal_m, 4 * a.calibrated_m) << what;
  EXPECT_EQ(a.held_out, 20u) << what;
  // Joints from images: honest σ (the 0.05° RMS target needs the full-size camera, docs/capture.md).
  EXPECT_GE(a.inside_3sigma, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(a.joints)))) << what;
  EXPECT_LT(a.z_rms, 1.5) << what;
  EXPECT_LT(a.joints_rms_deg, 0.15) << what << ": far worse than the readings' own 0.085 deg";
}

std::size_t samplesIn(const fs::path& dir) {
  try {
    return armcal::loadDataset(dir).samples.size();
  } catch (const std::exception&) {
    return 0;
  }
}

TEST(CliCapture, PlannedCaptureOnTheSimulatedRigMatchesSimulate) {
  const fs::path root = armcal::test::scratchDir("rig");
  // 1. The study the rig is compared with: the paper camera at half size (same field of view), map
  //    a, 40 O1-planned calibration poses + 20 held-out ones, seed 3. At half size the joints' σ on
  //    the weakest held-out poses is 0.2–0.7°, so the 0.05° RMS target is luck there (see
  //    docs/capture.md); the joints are checked for honest σ instead, on both datasets.
  const fs::path sim = root / "sim";
  const CliRun s = armcal(
      "simulate --camera-preset paper --camera-scale 0.5 --map-preset paper_a --poses 40 "
      "--held-out 20 --seed 3 -o " +
      q(sim));
  ASSERT_EQ(s.code, 0) << s.output;
  const armcal::Dataset study = armcal::loadDataset(sim);
  std::vector<std::vector<double>> cal_q, ho_q;
  std::vector<std::string> cal_n, ho_n;
  for (const auto& smp : study.samples) {
    (smp.held_out ? ho_q : cal_q).push_back(smp.q);
    (smp.held_out ? ho_n : cal_n).push_back(smp.name);
  }
  armcal::saveJointCsv(root / "plan.csv", cal_q, cal_n, {}, "deg", armcal::Overwrite::kRefuse);
  armcal::saveJointCsv(root / "held.csv", ho_q, ho_n, {}, "deg", armcal::Overwrite::kRefuse);

  // 2. The rig, with the same seed (the same true arm), started and stopped by this test.
  armcal::SimulatedRigOptions ro;
  ro.camera = armcal::test::scaledPaperCamera(0.5);
  ro.seed = 3;
  ro.joint_map = armcal::loadJointMap(fs::path(ARMCAL_SOURCE_DIR) / "examples/joint_map_reactor.yaml");
  armcal::SimulatedRig rig(ro);
  const fs::path rigdir = root / "rig";
  rig.writeFolder(rigdir, armcal::Overwrite::kRefuse);
  const fs::path cap = root / "cap";
  // The simulated bus answers from a thread of this test process, which a loaded CI machine may not
  // schedule within the 50 ms a real servo gets (it failed once: "servo 3 did not answer" after 50
  // samples at load 10); the test gives the bus 400 ms per try, as a user would on a slow USB hub.
  const std::string joints = rig.jointSpec() + "&timeout_ms=400";
  const std::string capture = "capture --source " + q(rig.cameraSpec()) + " --joints " + q(joints) + " --joint-map " +
                              q(rigdir / "joint_map.yaml") + " --poses " + q(root / "plan.csv") + " --held-out-poses " +
                              q(root / "held.csv") + " --speed-deg 150 --settle-time 0.25 -o " + q(cap);
  const std::string fresh = " --robot " + q(rigdir / "robot.yaml") + " --camera " + q(rigdir / "camera.yaml") +
                            " --map " + q(rigdir / "map.yaml");

  // 3. Nothing moves without --move.
  const std::vector<double> at_start = rig.servoPositions();
  const CliRun refused = armcal(capture + fresh);
  EXPECT_EQ(refused.code, 2) << refused.output;
  armcal::test::expectConsoleFits(refused.output, "armcal capture (without --move)");
  EXPECT_NE(refused.output.find("--move"), std::string::npos) << refused.output;
  EXPECT_EQ(rig.servoPositions(), at_start);
  EXPECT_EQ(samplesIn(cap), 0u);

  // 4. A servo fault part-way: the capture stops naming the servo, keeps what it wrote.
  std::atomic<bool> done{false};
  std::thread fault([&] {
    while (!done && samplesIn(cap) < 5) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!done) rig.bus().setMissing(6, true);  // the wrist-pitch servo stops answering
  });
  const CliRun broken = armcal(capture + fresh + " --move");
  done = true;
  fault.join();
  EXPECT_EQ(broken.code, 6) << broken.output;
  armcal::test::expectConsoleFits(broken.output, "armcal capture (a servo fault)");
  EXPECT_NE(broken.output.find("servo 6"), std::string::npos) << broken.output;
  const std::size_t kept = samplesIn(cap);
  EXPECT_GE(kept, 5u);
  EXPECT_LT(kept, 60u);

  // 5. --resume finishes it from where it stopped.
  rig.bus().setMissing(6, false);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t before_last = kept;  // samples in the dataset when the last --resume started
  CliRun resumed = armcal(capture + " --move --resume");
  // The fake GigE camera's control link on the loopback is sometimes lost on a loaded machine
  // (Aravis reports "the connection was lost"; README, known limitations). A user resumes the
  // capture after such a device failure, so does the test: at most twice more, each time keeping
  // every sample taken.
  for (int again = 0; again < 2 && resumed.code == 6 &&
                      resumed.output.find("the camera stopped delivering frames") != std::string::npos;
       ++again) {
    before_last = samplesIn(cap);
    std::printf("the rig's camera link was lost after %zu samples; resuming again\n", before_last);
    resumed = armcal(capture + " --move --resume");
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  armcal::test::expectConsoleFits(resumed.output, "armcal capture --resume");
  std::printf("capture --resume: %zu poses in %.1f s\n", 60 - kept, secs);
  EXPECT_NE(resumed.output.find(std::to_string(before_last) + " from before"), std::string::npos) << resumed.output;
  const armcal::Dataset got = armcal::loadDataset(cap);
  ASSERT_EQ(got.samples.size(), 60u) << resumed.output;
  EXPECT_EQ(got.heldOutIndices().size(), 20u);
  EXPECT_EQ(got.camera_source, rig.cameraSpec());
  EXPECT_EQ(got.joint_source, joints);
  for (const auto& smp : got.samples) {
    ASSERT_TRUE(smp.device_timestamp_ns.has_value()) << smp.name;
    EXPECT_GT(*smp.device_timestamp_ns, 0) << smp.name;
    // The arm went where the plan said: readings equal the plan's (whole ticks).
    const auto& planned = study.samples[&smp - &got.samples[0]];
    for (std::size_t j = 0; j < 5; ++j) EXPECT_NEAR(smp.q[j], planned.q[j], 1e-6) << smp.name;
  }

  // 6. The truth, then the targets, on both datasets.
  const fs::path truth = root / "cap_truth";
  const CliRun t = armcal("sim-rig truth --rig " + q(rigdir) + " --capture " + q(cap) + " -o " + q(truth));
  ASSERT_EQ(t.code, 0) << t.output;
  armcal::test::expectConsoleFits(t.output, "armcal sim-rig truth");
  expectTargets(identifyAndEstimate(sim), "simulate");
  expectTargets(identifyAndEstimate(truth), "capture on the rig");
}

}  // namespace
