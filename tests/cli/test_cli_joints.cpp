// `armcal joints` run as a user would, against the simulated Dynamixel bus on a pty (the Reactor's
// seven AX-12A servos with examples/joint_map_reactor.yaml) and against line feeds.
#include <gtest/gtest.h>

#include <fstream>

#include "armcal/devices/simulated_dynamixel_bus.hpp"
#include "support/cli_run.hpp"
#include "support/console_width.hpp"
#include "support/test_support.hpp"

namespace {

using armcal::test::runArmcalCli;

const std::string kMap = std::string(ARMCAL_SOURCE_DIR) + "/examples/joint_map_reactor.yaml";

std::vector<armcal::SimulatedServo> reactor() {
  // Mirrored pairs (2, 3) and (4, 5) sit at mirrored ticks: 1024 − t.
  return {{1, "AX-12A", 512}, {2, "AX-12A", 600}, {3, "AX-12A", 424}, {4, "AX-12A", 400},
          {5, "AX-12A", 624}, {6, "AX-12A", 700}, {7, "AX-12A", 100}};
}

TEST(CliJoints, OnceOnTheSimulatedReactor) {
  armcal::SimulatedDynamixelBus bus(reactor());
  const std::string cmd =
      "joints --source dynamixel:" + bus.slavePath() + " --map " + kMap + " --robot phantomx_reactor --once";
  auto r = runArmcalCli(cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  armcal::test::expectConsoleFits(r.output, "armcal joints --once");
  EXPECT_NE(r.output.find("servos 1 2 3 4 5 6 7 (one read per servo)"), std::string::npos) << r.output;
  // Radians by default (docs/cli.md): q2 = (600 − 512) · 300/1024 = 25.78° = 0.4500 rad;
  // q5 = (100 − 512) · 300/1024 = −120.70° = −2.1067 rad.
  EXPECT_NE(r.output.find("joints [rad]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("q2 +0.4500 [600]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("q5 -2.1067 [100]"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("°"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("FAULT"), std::string::npos) << r.output;
  // Degrees with --deg.
  r = runArmcalCli(cmd + " --deg");
  ASSERT_EQ(r.code, 0) << r.output;
  armcal::test::expectConsoleFits(r.output, "armcal joints --once --deg");
  EXPECT_NE(r.output.find("joints [deg]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("q2 +25.78° [600]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("q5 -120.70° [100]"), std::string::npos) << r.output;
}

TEST(CliJoints, TheOldUnitsOptionIsRefusedWithTheNewForm) {
  // `--units deg|rad` gave way to --deg (docs/cli.md): refused before the source is opened.
  const std::string cmd = "joints --source lines:x --joints 2 --units ";
  auto r = runArmcalCli(cmd + "deg");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("armcal joints: error: --units deg is now --deg (printed angles are radians unless --deg"),
            std::string::npos)
      << r.output;
  r = runArmcalCli(cmd + "rad");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--units rad is now the default: leave it out"), std::string::npos) << r.output;
  r = runArmcalCli(cmd + "grad");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--units is now --deg"), std::string::npos) << r.output;
}

TEST(CliJoints, FaultsAndFailuresGiveExitCode6) {
  armcal::SimulatedDynamixelBus bus(reactor());
  bus.setErrorBits(6, 0x04);
  auto r = runArmcalCli("joints --source dynamixel:" + bus.slavePath() + " --map " + kMap + " --once");
  EXPECT_EQ(r.code, 6) << r.output;
  armcal::test::expectConsoleFits(r.output, "armcal joints (a servo fault)");
  EXPECT_NE(r.output.find("FAULT " + bus.slavePath() + ": servo 6 (joint 4 'q4'): overheating error"),
            std::string::npos)
      << r.output;
  bus.setErrorBits(6, 0);
  bus.setMissing(5, true);
  r = runArmcalCli("joints --source 'dynamixel:" + bus.slavePath() + "?timeout_ms=40' --map " + kMap + " --once");
  EXPECT_EQ(r.code, 6) << r.output;
  EXPECT_NE(r.output.find("armcal joints: error: " + bus.slavePath() +
                          " (protocol 1.0, 1000000 baud): servo 5 did not answer a ping"),
            std::string::npos)
      << r.output;
}

TEST(CliJoints, LineFeedFromAFileAndBadInput) {
  const auto dir = armcal::test::scratchDir("feed");
  std::ofstream(dir / "feed.txt") << "# units: deg\n0 1 2\n0.1 3 4\n";
  auto r = runArmcalCli("joints --source lines:" + (dir / "feed.txt").string() + " --joints 2 --rate 1000");
  ASSERT_EQ(r.code, 0) << r.output;
  armcal::test::expectConsoleFits(r.output, "armcal joints --source lines:FILE");
  EXPECT_NE(r.output.find("q2 +0.0698"), std::string::npos) << r.output;  // 4° in radians
  EXPECT_NE(r.output.find("end of the feed after 2 readings"), std::string::npos) << r.output;
  std::ofstream(dir / "bad.txt") << "# units: deg\n0 1 2\n0.1 3\n";
  r = runArmcalCli("joints --source lines:" + (dir / "bad.txt").string() + " --joints 2 --rate 1000");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.txt: line 3: expected 3 numbers (t and 2 joints), got 2"), std::string::npos)
      << r.output;
  r = runArmcalCli("joints --source dynamixel:/dev/ttyUSB9 --joints 5");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--joints: only a line feed"), std::string::npos) << r.output;
  r = runArmcalCli("joints --source lines:- --joints 2 --rate 0");
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
