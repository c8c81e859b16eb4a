// `armcal track` from a live GigE camera with a joint source beside it: this test serves a
// simulated study's renders through the fake GigE camera on 127.0.0.1 (software-triggered: frame k
// is sample k) and the study's quantised readings as a line feed, then checks every CSV row
// against the truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "armcal/calibration/simulation.hpp"
#include "armcal/devices/fake_gige_camera.hpp"
#include "estimation/estimation_study.hpp"
#include "support/cli_run.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column '" << name << "'";
  return 0;
}

TEST(CliTrackLive, GigECameraWithAJointFeedGivesReadingAndDifferencePerFrame) {
  const fs::path dir = test::scratchDir("live");
  const test::Study study = test::makeStudy(4, 3, test::scaledPaperCamera(0.4));
  writeSimulatedDataset(dir / "sim", study.options, study.plan, Overwrite::kRefuse, {});
  std::vector<cv::Mat> frames;
  for (std::size_t k = 0; k < study.plan.samples.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "s%03zu.png", k);
    frames.push_back(cv::imread((dir / "sim" / "images" / name).string(), cv::IMREAD_GRAYSCALE));
    ASSERT_FALSE(frames.back().empty()) << name;
  }
  {
    std::ofstream feed(dir / "feed.txt");
    feed << "# format: armcal.joint_feed 1\n# units: rad\n";
    feed.precision(17);
    for (std::size_t k = 0; k < study.plan.samples.size(); ++k) {
      feed << 0.1 * k;
      for (int i = 0; i < study.plan.samples[k].q_read.size(); ++i) feed << " " << study.plan.samples[k].q_read[i];
      feed << "\n";
    }
  }
  FakeGigECameraOptions o;
  o.serial = "armcal-live";
  o.width = study.options.camera.width;
  o.height = study.options.camera.height;
  o.port_wait_s = 120;
  FakeGigECamera cam([&](const FakeFrameRequest& r) { return frames[r.frame % frames.size()]; }, o);

  const fs::path sim = dir / "sim";
  const std::string args =
      "track --robot '" + (sim / "robot_true.yaml").string() + "' --camera '" + (sim / "camera.yaml").string() +
      "' --map '" + (sim / "map.yaml").string() + "' --hand-eye '" + (sim / "truth.yaml").string() +
      "' 'aravis:armcal-live?trigger=software&pixel_format=Mono8' --joints 'lines:" + (dir / "feed.txt").string() +
      "' -o '" + (dir / "live.csv").string() + "' --max-frames 4";
  const test::CliRun r = test::runArmcalCli(args);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("estimate - reading: q1 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lost by the camera link"), std::string::npos) << r.output;

  std::ifstream in(dir / "live.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> header = split(line);
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    const SimulatedSample& s = study.plan.samples[rows];
    EXPECT_EQ(cells[column(header, "status")], "ok") << line;
    for (int i = 0; i < 5; ++i) {
      const std::string q = "q" + std::to_string(i + 1);
      const double reading = std::stod(cells[column(header, "reading_" + q + " [rad]")]);
      const double estimate = std::stod(cells[column(header, q + " [rad]")]);
      const double diff = std::stod(cells[column(header, q + "-reading [rad]")]);
      EXPECT_NEAR(reading, s.q_read[i], 1e-9) << "row " << rows << " " << q;
      EXPECT_NEAR(diff, estimate - reading, 1e-9);
      // The estimate is the true angle (to the image's precision), so the difference is the
      // reading's quantisation error.
      EXPECT_NEAR(diff, s.q_true[i] - s.q_read[i], 0.1 * M_PI / 180) << "row " << rows << " " << q;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4u);
  EXPECT_EQ(cam.framesServed(), 4u);
}

}  // namespace
}  // namespace armcal
