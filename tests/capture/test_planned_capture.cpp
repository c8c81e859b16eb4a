// The planned and manual capture loops against small test doubles of the devices (a joint driver
// whose arm moves in steps of a simulated clock, a frame source rendering the map from the true
// pose): settle waiting, goal check, exposure check, map check, resume. The real devices path is
// tested end to end on the simulated rig (tests/cli/test_cli_capture.cpp).
#include <gtest/gtest.h>

#include "armcal/calibration/simulation.hpp"
#include "armcal/capture/manual_capture.hpp"
#include "armcal/capture/planned_capture.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "estimation/estimation_study.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

using armcal::units::kRadPerDeg;

/// An arm that reaches its goal after `steps_to_settle` reads, with the moving flag up until then.
/// `jitter_at_read` makes one read report a joint off by 0.5° (a knock during the exposure).
class FakeArm : public JointDriver {
 public:
  explicit FakeArm(int n) : q_(Eigen::VectorXd::Zero(n)), goal_(q_) {}
  JointReading read() override {
    if (fail_after_ >= 0 && reads_ >= fail_after_) throw DeviceError("/dev/fake: servo 4: no status packet");
    ++reads_;
    t_ += 0.05;
    if (remaining_ > 0 && --remaining_ == 0) q_ = goal_ + offset_;
    JointReading r;
    r.q = q_;
    if (reads_ == jitter_at_read_) r.q[1] += 0.5 * kRadPerDeg;
    r.timestamp_s = t_;
    r.moving = remaining_ > 0;
    return r;
  }
  std::size_t jointCount() const override { return static_cast<std::size_t>(q_.size()); }
  std::string description() const override { return "fake arm"; }
  void setTorque(bool on) override { torque_ = on; }
  void moveTo(const Eigen::VectorXd& q, double speed) override {
    ASSERT_GT(speed, 0);
    goal_ = q;
    remaining_ = stuck_ ? 1000000 : 4;
    ++moves_;
  }
  Eigen::VectorXd q_, goal_, offset_ = Eigen::VectorXd::Zero(5);
  int remaining_ = 0, moves_ = 0, reads_ = 0, jitter_at_read_ = -1, fail_after_ = -1;
  double t_ = 0;
  bool torque_ = false, stuck_ = false;
};

/// Frames rendered from the TRUE arm at the fake arm's current position.
class RenderedSource : public FrameSource {
 public:
  RenderedSource(const test::Study& s, const FakeArm& arm) : study_(s), arm_(arm) {}
  FrameRead next(Frame& f) override {
    f.image = test::renderAt(study_, arm_.q_, ++count_);
    f.index = count_;
    f.device_timestamp_ns = 1000000000LL * count_;
    return FrameRead::kFrame;
  }
  FrameSourceKind kind() const override { return FrameSourceKind::kCamera; }
  std::string description() const override { return "rendered camera"; }
  cv::Size frameSize() const override { return {study_.options.camera.width, study_.options.camera.height}; }
  const test::Study& study_;
  const FakeArm& arm_;
  std::size_t count_ = 0;
};

struct Bench {
  test::Study study = test::makeStudy(4, 5, test::scaledPaperCamera(0.25));
  std::vector<CapturePose> poses;
  Bench() {
    for (std::size_t k = 0; k < study.plan.samples.size(); ++k) {
      poses.push_back({"s00" + std::to_string(k), study.plan.samples[k].q_true, k == 3});
    }
  }
  CaptureDataset dataset(const std::filesystem::path& dir) const {
    CaptureSetup c;
    c.robot = study.options.nominal;
    c.camera = study.options.camera;
    c.map = study.options.map;
    return CaptureDataset::create(dir, c, Overwrite::kRefuse);
  }
};

PlannedCaptureOptions fastOptions() {
  PlannedCaptureOptions o;
  o.poll_s = 0;
  o.settle.stable_s = 0.2;  // 4 reads of the fake clock
  o.settle.timeout_s = 5;
  o.sample.frames = 2;
  o.sample.flush_frames = 1;
  return o;
}

TEST(PlannedCapture, SettlesChecksAndWritesEveryPoseThenResumes) {
  const Bench s;
  const auto dir = test::scratchDir("planned");
  FakeArm arm(5);
  RenderedSource cam(s.study, arm);
  CaptureDataset ds = s.dataset(dir);
  std::vector<PoseReport> seen;
  // Stop after two poses, as Ctrl-C would.
  int reports = 0;
  PlannedCaptureSummary sum = runPlannedCapture(
      arm, cam, ds, s.poses, fastOptions(),
      [&](const PoseReport& r) {
        seen.push_back(r);
        ++reports;
      },
      [&] { return reports >= 2; });
  EXPECT_TRUE(sum.stopped);
  EXPECT_EQ(sum.captured, 2u);
  EXPECT_TRUE(arm.torque_);
  ASSERT_EQ(loadDataset(dir).samples.size(), 2u);
  // Resume: the two done are skipped without moving, the rest captured.
  CaptureDataset again = CaptureDataset::resume(dir);
  const int moves_before = arm.moves_;
  sum = runPlannedCapture(arm, cam, again, s.poses, fastOptions());
  EXPECT_EQ(sum.already_done, 2u);
  EXPECT_EQ(sum.captured, 2u);
  EXPECT_EQ(arm.moves_ - moves_before, 2);
  const Dataset d = loadDataset(dir);
  ASSERT_EQ(d.samples.size(), 4u);
  EXPECT_TRUE(d.samples[3].held_out);
  EXPECT_FALSE(d.samples[0].held_out);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(d.samples[k].name, s.poses[k].name);
    for (int j = 0; j < 5; ++j) EXPECT_NEAR(d.samples[k].q[j], s.poses[k].q[j], 1e-9);
    ASSERT_TRUE(d.samples[k].device_timestamp_ns.has_value());
    ASSERT_TRUE(d.samples[k].joints_time_s.has_value());
    EXPECT_LT((*d.samples[k].joints_time_s)[0], (*d.samples[k].joints_time_s)[1]);
  }
}

TEST(PlannedCapture, RejectsAMissedGoalAndAKnockDuringTheExposure) {
  const Bench s;
  const auto dir = test::scratchDir("reject");
  FakeArm arm(5);
  RenderedSource cam(s.study, arm);
  CaptureDataset ds = s.dataset(dir);
  std::vector<CapturePose> one(s.poses.begin(), s.poses.begin() + 1);
  // The arm stops 3° short on joint 3: blocked.
  arm.offset_[2] = -3 * kRadPerDeg;
  PlannedCaptureOptions o = fastOptions();
  PlannedCaptureSummary sum = runPlannedCapture(arm, cam, ds, one, o);
  EXPECT_EQ(sum.rejected, 1u);
  EXPECT_NE(sum.reports[0].reason.find("joint 3 settled 3.00 deg from its goal"), std::string::npos)
      << sum.reports[0].reason;
  EXPECT_EQ(ds.size(), 0u);
  // A knock between the "before" and "after" readings: rejected on the only attempt.
  arm.offset_.setZero();
  o.attempts = 1;
  arm.jitter_at_read_ = arm.reads_ + 4 /*move*/ + 4 /*settle*/ + 2 /*before, after*/;
  sum = runPlannedCapture(arm, cam, ds, one, o);
  EXPECT_EQ(sum.rejected, 1u);
  EXPECT_NE(sum.reports[0].reason.find("during the exposure"), std::string::npos) << sum.reports[0].reason;
  // With a second attempt the pose is captured.
  arm.jitter_at_read_ = arm.reads_ + 10;
  o.attempts = 2;
  sum = runPlannedCapture(arm, cam, ds, one, o);
  EXPECT_EQ(sum.captured, 1u) << sum.reports[0].reason;
}

TEST(PlannedCapture, DeviceFaultsAndTimeoutsStopWithTheSamplesKept) {
  const Bench s;
  const auto dir = test::scratchDir("fault");
  FakeArm arm(5);
  RenderedSource cam(s.study, arm);
  CaptureDataset ds = s.dataset(dir);
  arm.fail_after_ = 15;  // in the second pose (a pose takes ~11 reads)
  try {
    runPlannedCapture(arm, cam, ds, s.poses, fastOptions());
    FAIL() << "expected DeviceError";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("servo 4"), std::string::npos) << e.what();
  }
  EXPECT_EQ(loadDataset(dir).samples.size(), 1u);
  // A joint that never stops drifting: the settle timeout names the pose.
  arm.fail_after_ = -1;
  PlannedCaptureOptions o = fastOptions();
  o.settle.timeout_s = 1.0;
  arm.stuck_ = true;  // the moving flag never clears
  std::vector<CapturePose> second(s.poses.begin() + 1, s.poses.begin() + 2);
  EXPECT_THROW(
      {
        try {
          runPlannedCapture(arm, cam, ds, second, o);
        } catch (const DeviceError& e) {
          EXPECT_NE(std::string(e.what()).find("pose 's001'"), std::string::npos) << e.what();
          throw;
        }
      },
      DeviceError);
  EXPECT_EQ(loadDataset(dir).samples.size(), 1u);
}

TEST(ManualCapture, SamplesWhenStillAtANewPoseAndOnRequest) {
  const Bench s;
  const auto dir = test::scratchDir("manual");
  FakeArm arm(5);
  RenderedSource cam(s.study, arm);
  CaptureDataset ds = s.dataset(dir);
  ManualCaptureOptions o;
  o.auto_still_s = 0.3;
  o.settle.stable_s = 0.1;
  o.sample.frames = 1;
  o.sample.flush_frames = 0;
  o.count = 2;
  // The "user" moves the arm to pose 0, later to pose 1; the capture must take each once.
  arm.q_ = s.poses[0].q;
  int loops = 0;
  std::vector<std::string> events;
  ManualCaptureSummary sum = runManualCapture(
      arm, cam, ds, o,
      [&](const ManualCaptureStatus& st) {
        ++loops;
        if (!st.last_event.empty()) events.push_back(st.last_event);
        if (loops == 12) arm.q_ = s.poses[1].q;
        EXPECT_FALSE(st.coverage.empty());
      },
      {}, [&] { return loops > 60; });
  EXPECT_EQ(sum.captured, 2u);
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_EQ(ds.dataset().samples[0].name, "s000");
  EXPECT_NEAR(ds.dataset().samples[1].q[0], s.poses[1].q[0], 1e-12);
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events[0].find("s000 captured"), std::string::npos) << events[0];
  // On request (a key press) without waiting for stillness.
  o.auto_still_s = 0;
  o.count = 1;
  int asked = 0;
  sum = runManualCapture(
      arm, cam, ds, o, {}, [&] { return ++asked == 3; }, [&] { return asked > 10; });
  EXPECT_EQ(sum.captured, 1u);
  EXPECT_EQ(ds.size(), 3u);
  EXPECT_EQ(nextSampleName(ds), "s003");
}

}  // namespace
}  // namespace armcal
