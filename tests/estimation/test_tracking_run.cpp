// The tracking loop: a camera that disconnects mid-stream (what was measured is kept), a stream that
// changes size, frames without the map, and continuity + detection hints on a moving arm.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "armcal/core/error.hpp"
#include "armcal/estimation/line_log.hpp"
#include "armcal/estimation/tracking_run.hpp"
#include "estimation/estimation_study.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

// A scripted "camera": delivers the given frames, then fails every read (unplugged).
class ScriptedCamera : public FrameSource {
 public:
  explicit ScriptedCamera(std::vector<cv::Mat> frames) : frames_(std::move(frames)) {}
  FrameRead next(Frame& f) override {
    if (pos_ < frames_.size()) {
      f.image = frames_[pos_];
      f.index = pos_;
      f.timestamp_s = pos_ * 0.1;
      f.name = "frame " + std::to_string(pos_);
      ++pos_;
      return FrameRead::kFrame;
    }
    if (++failures_ >= 3) {
      message_ = "camera 'scripted' stopped delivering frames";
      return FrameRead::kDisconnected;
    }
    return FrameRead::kDropped;
  }
  FrameSourceKind kind() const override { return FrameSourceKind::kCamera; }
  std::string description() const override { return "camera 'scripted'"; }
  cv::Size frameSize() const override { return {0, 0}; }
  std::string endMessage() const override { return message_; }

 private:
  std::vector<cv::Mat> frames_;
  std::size_t pos_ = 0;
  int failures_ = 0;
  std::string message_;
};

class TrackingRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { study_ = new test::Study(test::makeStudy(1, 4, test::scaledPaperCamera(0.25))); }
  static void TearDownTestSuite() { delete study_; }
  static test::Study* study_;
};
test::Study* TrackingRun::study_ = nullptr;

TEST_F(TrackingRun, DisconnectMidStreamKeepsWhatWasMeasured) {
  const CameraOnArm& s = study_->truth_setup;
  const Eigen::VectorXd q = study_->plan.samples[0].q_true;
  std::vector<cv::Mat> frames{test::renderAt(*study_, q, 1),
                              cv::Mat(s.camera.height, s.camera.width, CV_8UC1, cv::Scalar(90)),
                              test::renderAt(*study_, q, 2)};
  ScriptedCamera cam(frames);
  ArmTracker tracker(s);
  const std::filesystem::path dir = test::scratchDir("disc");
  LineLog log(dir / "j.csv", Overwrite::kRefuse);
  std::vector<EstimateStatus> seen;
  int skipped = 0;
  const TrackingOutcome out = runTracking(
      cam, tracker,
      [&](const Frame&, const TrackedFrame& t) {
        seen.push_back(t.estimate.status);
        log.writeLine(toString(t.estimate.status));
      },
      {}, [&](const Frame&, const std::string&) { ++skipped; });
  EXPECT_EQ(out.stop, TrackingStop::kDisconnected);
  EXPECT_NE(out.message.find("stopped delivering"), std::string::npos);
  EXPECT_EQ(out.processed, 3u);
  EXPECT_EQ(skipped, 2);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], EstimateStatus::kOk);
  EXPECT_EQ(seen[1], EstimateStatus::kMapNotFound);
  EXPECT_EQ(seen[2], EstimateStatus::kOk) << "tracking resumes when the map comes back";
  EXPECT_EQ(tracker.counters().map_missing, 1u);
  EXPECT_EQ(tracker.counters().dropped, 2u);
  std::ifstream in(dir / "j.csv");
  std::string all((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(all, "ok\nmap_not_found\nok\n");
}

TEST_F(TrackingRun, ProgressCountsTheFramesOfAFolderAndNothingForACamera) {
  const CameraOnArm& s = study_->truth_setup;
  const Eigen::VectorXd q = study_->plan.samples[0].q_true;
  const std::filesystem::path dir = test::scratchDir("progress");
  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), test::renderAt(*study_, q, 1)));
  std::ofstream(dir / "b.png") << "not a PNG";  // dropped, and counted
  ASSERT_TRUE(cv::imwrite((dir / "c.png").string(), test::renderAt(*study_, q, 2)));
  const std::unique_ptr<FrameSource> folder = openFrameSource(dir.string(), {});
  EXPECT_EQ(folder->frameCount(), 3u);
  ArmTracker tracker(s);
  std::vector<std::string> calls;
  const auto record = [&](std::size_t done, std::size_t total, const std::string& what) {
    calls.push_back(std::to_string(done) + "/" + std::to_string(total) + " " + what);
  };
  const TrackingOutcome out = runTracking(
      *folder, tracker, [](const Frame&, const TrackedFrame&) {}, {}, {}, 0, "camera", {}, record);
  EXPECT_EQ(out.processed, 2u);
  EXPECT_EQ(calls, (std::vector<std::string>{"1/3 a.png", "2/3 b.png", "3/3 c.png"}));
  // A live camera does not know its length: no progress.
  ScriptedCamera cam(std::vector<cv::Mat>{test::renderAt(*study_, q, 3)});
  ArmTracker live(s);
  calls.clear();
  runTracking(
      cam, live, [](const Frame&, const TrackedFrame&) {}, {}, {}, 0, "camera", {}, record);
  EXPECT_EQ(cam.frameCount(), 0u);
  EXPECT_TRUE(calls.empty());
}

TEST_F(TrackingRun, AStreamOfAnotherSizeIsRefusedNamingBothSizes) {
  const CameraOnArm& s = study_->truth_setup;
  ScriptedCamera cam(std::vector<cv::Mat>{cv::Mat(100, 120, CV_8UC1, cv::Scalar(0))});
  ArmTracker tracker(s);
  try {
    runTracking(
        cam, tracker, [](const Frame&, const TrackedFrame&) { FAIL() << "processed a wrong-size frame"; }, {}, {}, 0,
        "cam.yaml");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("120x100"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(s.camera.width) + "x" + std::to_string(s.camera.height)), std::string::npos) << m;
  }
}

// A smooth motion: every frame from the third on is detected at the pose predicted from the previous
// two (constant joint velocity), and the
// estimate stays on the branch of the previous frame (the truth's), within its uncertainty.
TEST_F(TrackingRun, MovingArmUsesHintsAndStaysOnItsBranch) {
  const CameraOnArm& s = study_->truth_setup;
  const Eigen::VectorXd q0 = study_->plan.samples[0].q_true;
  ArmTracker tracker(s);
  const int n = 8;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q = q0;
    for (int j = 0; j < 5; ++j) q[j] += 0.5 * M_PI / 180 * std::sin(0.4 * k + j);
    const TrackedFrame t =
        tracker.process(test::renderAt(*study_, q, 10 + k), k, k / 23.0, k == 0 ? q0 : Eigen::VectorXd());
    ASSERT_EQ(t.estimate.status, EstimateStatus::kOk) << k << ": " << t.estimate.message;
    if (k > 1) {
      EXPECT_TRUE(t.hinted) << "frame " << k << ": predicted at constant joint velocity";
    }
    for (int j = 0; j < 5; ++j)
      EXPECT_LT(std::abs(t.estimate.q[j] - q[j]), 5 * t.estimate.sigma[j] + 1e-6) << k << " " << j;
  }
  EXPECT_EQ(tracker.counters().estimated, static_cast<std::size_t>(n));
  EXPECT_GE(tracker.counters().hinted, static_cast<std::size_t>(n - 2));
}

}  // namespace
}  // namespace armcal
