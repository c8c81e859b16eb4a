// The capture's dataset writer: the armcal.dataset format, one complete sample at a time, resume.
#include <gtest/gtest.h>

#include "armcal/calibration/simulation.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/capture/capture_dataset.hpp"
#include "armcal/core/error.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;

CaptureSetup smallSetup() {
  CaptureSetup s;
  s.robot = phantomxReactor();
  s.camera = paperBaslerCamera();
  s.camera.width = 64;
  s.camera.height = 48;
  s.camera.cx = 31.5;
  s.camera.cy = 23.5;
  s.map = markerMapPreset("paper_a");
  s.joint_units = "deg";
  s.joint_resolution = 300.0 / 1024 * M_PI / 180;
  s.description = "captured by a test";
  s.camera_source = "aravis:armcal-test?trigger=software";
  s.joint_source = "dynamixel:/dev/pts/99?baud=1000000";
  return s;
}

DatasetSample sample(const std::string& name, double q0, std::int64_t ts) {
  DatasetSample s;
  s.name = name;
  s.q = {q0, 0.1, -0.2, 0.3, -0.4};
  s.device_timestamp_ns = ts;
  s.joints_time_s = std::array<double, 2>{1.5, 1.75};
  return s;
}

TEST(CaptureDataset, AppendsCompleteSamplesAndResumes) {
  const fs::path dir = test::scratchDir("cap");
  const CaptureSetup setup = smallSetup();
  const cv::Mat img(48, 64, CV_8UC1, cv::Scalar(77));
  {
    CaptureDataset ds = CaptureDataset::create(dir, setup, Overwrite::kRefuse);
    EXPECT_FALSE(fs::exists(dir / "dataset.yaml")) << "no dataset.yaml before the first sample";
    EXPECT_TRUE(fs::exists(dir / "robot.yaml"));
    ds.append(sample("s000", 0.5, 1234567890123LL), img);
    ds.append(sample("s001", 0.6, 1234567890999LL), img);
    EXPECT_EQ(ds.size(), 2u);
    // A bad sample changes nothing.
    EXPECT_THROW(ds.append(sample("s001", 0.7, 1), img), InputError);
    EXPECT_THROW(ds.append(sample("s002", 0.7, 1), cv::Mat(10, 10, CV_8UC1)), InputError);
    DatasetSample short_q = sample("s002", 0.7, 1);
    short_q.q.pop_back();
    EXPECT_THROW(ds.append(short_q, img), InputError);
    EXPECT_FALSE(fs::exists(dir / "images/s002.png"));
  }
  // What any command reads: the existing format, with the capture's fields.
  const Dataset d = loadDataset(dir);
  ASSERT_EQ(d.samples.size(), 2u);
  EXPECT_EQ(d.samples[1].name, "s001");
  EXPECT_EQ(d.samples[1].image, fs::path("images/s001.png"));
  EXPECT_NEAR(d.samples[1].q[0], 0.6, 1e-12);
  ASSERT_TRUE(d.samples[1].device_timestamp_ns.has_value());
  EXPECT_EQ(*d.samples[1].device_timestamp_ns, 1234567890999LL);
  ASSERT_TRUE(d.samples[0].joints_time_s.has_value());
  EXPECT_DOUBLE_EQ((*d.samples[0].joints_time_s)[1], 1.75);
  EXPECT_EQ(d.camera_source, setup.camera_source);
  EXPECT_EQ(d.joint_source, setup.joint_source);
  EXPECT_EQ(d.description, setup.description);
  EXPECT_EQ(d.joint_units, "deg");
  EXPECT_NEAR(d.joint_resolution, setup.joint_resolution, 1e-12);
  EXPECT_EQ(readGrayImage(d.resolve(d.samples[0].image)).at<std::uint8_t>(5, 5), 77);

  // Starting again in the same folder is refused; --resume continues it.
  EXPECT_THROW(CaptureDataset::create(dir, setup, Overwrite::kRefuse), InputError);
  CaptureDataset again = CaptureDataset::resume(dir);
  EXPECT_TRUE(again.contains("s000"));
  EXPECT_FALSE(again.contains("s002"));
  EXPECT_EQ(again.camera().width, 64);
  EXPECT_EQ(again.robot().dof(), 5);
  again.append(sample("s002", 0.8, 5), img);
  EXPECT_EQ(loadDataset(dir).samples.size(), 3u);

  // Nothing to resume in an empty folder: a clear error.
  const fs::path empty = test::scratchDir("empty");
  try {
    CaptureDataset::resume(empty);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing to resume"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armcal
