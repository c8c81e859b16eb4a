// `armcal fk`, `armcal ik`, `armcal plot-arm` run as a user would: outputs, JSON, exit codes and
// messages on bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "support/test_support.hpp"

namespace {

struct CmdResult {
  int code = -1;
  std::string out, err;
};

// Runs `armcal <args>`; stdout and stderr captured separately.
CmdResult armcalRun(const std::string& args, const std::filesystem::path& dir) {
  const std::string err_file = (dir / "stderr.txt").string();
  const std::string cmd = std::string(ARMCAL_EXE) + " " + args + " 2>" + err_file;
  CmdResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err_file);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  return r;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

using armcal::units::kRadPerDeg;

TEST(CliKinematics, FkPrintsHtmPositionRpyAndJson) {
  const auto dir = armcal::test::scratchDir("fk");
  CmdResult r = armcalRun("fk --robot phantomx_reactor --deg -- -70.14 0.59 90 -0.59 -150", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "base_T_ee")) << r.out;
  EXPECT_TRUE(contains(r.out, "roll [deg]")) << r.out;
  r = armcalRun("fk --robot phantomx_reactor --json - --frames 0.1 -0.2 0.3 0.4 -0.5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "armcal.fk");
  EXPECT_EQ(j["format_version"], 1);
  Eigen::VectorXd q(5);
  q << 0.1, -0.2, 0.3, 0.4, -0.5;
  const armcal::Pose T = armcal::forwardKinematics(armcal::phantomxReactor(), q);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["position_m"][k].get<double>(), T.translation()[k], 1e-15);
  for (int k = 0; k < 16; ++k) EXPECT_NEAR(j["base_T_ee"][k].get<double>(), T.matrix()(k / 4, k % 4), 1e-15);
  EXPECT_EQ(j["base_T_frames"].size(), 6u);
}

TEST(CliKinematics, FkBadInput) {
  const auto dir = armcal::test::scratchDir("fkbad");
  CmdResult r = armcalRun("fk --robot phantomx_reactor 1 2 3", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "expected 5 joint values for 'phantomx_reactor', got 3")) << r.err;
  r = armcalRun("fk 0 0 nan 0 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "joint 3 (q3) is not a finite number")) << r.err;
  r = armcalRun("fk 0 0 inf 0 0", dir);
  EXPECT_EQ(r.code, 2);
  r = armcalRun("fk 0 0 abc 0 0", dir);
  EXPECT_EQ(r.code, 2);
  // Outside the limits: refused, or computed with a warning.
  r = armcalRun("fk --deg 0 0 0 0 170", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "q5 = 170.00 deg outside [-150.00, 150.00] deg")) << r.err;
  EXPECT_TRUE(contains(r.err, "--allow-outside-limits")) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = armcalRun("fk --deg --allow-outside-limits 0 0 0 0 170", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.err, "warning")) << r.err;
  EXPECT_TRUE(contains(r.out, "base_T_ee"));
  // Malformed robot files name the file and the field.
  const auto bad = dir / "bad.yaml";
  std::ofstream(bad) << "name: x\nunits: {length: cm, angle: deg}\njoints:\n  - {b: 1, a: oops, alpha: 0}\n";
  r = armcalRun("fk --robot " + bad.string() + " 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, bad.string() + ": joints[0]: field 'a': expected a number, got 'oops'")) << r.err;
  std::ofstream(dir / "bad2.yaml") << "name: x\njoints: [\n";
  r = armcalRun("fk --robot " + (dir / "bad2.yaml").string() + " 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "YAML syntax error")) << r.err;
  r = armcalRun("fk --robot no_such_robot 0 0 0 0 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "neither a preset")) << r.err;
}

TEST(CliKinematics, IkTable5TargetPrintsEveryTrueSolution) {
  const auto dir = armcal::test::scratchDir("ik5");
  const std::string target = "--position 0.0334 -0.1908 0.1834 --approach 0.33983 -0.94049 0";
  // 5-D (roll free): both elbows, in limits.
  CmdResult r = armcalRun("ik --robot phantomx_reactor --deg " + target + " --json -", dir);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "armcal.ik");
  ASSERT_EQ(j["solutions"].size(), 2u);
  const armcal::RobotModel arm = armcal::phantomxReactor();
  bool row3 = false;
  for (const auto& s : j["solutions"]) {
    Eigen::VectorXd q(5);
    for (int i = 0; i < 5; ++i) q[i] = s["q"][i].get<double>();
    // Independent FK check of every printed solution.
    const armcal::Pose T = armcal::forwardKinematics(arm, q);
    EXPECT_LT((T.translation() - Eigen::Vector3d(0.0334, -0.1908, 0.1834)).norm(), 1e-9);
    EXPECT_LT(s["position_error_m"].get<double>(), 1e-9);
    EXPECT_TRUE(s["within_limits"].get<bool>());
    row3 = row3 || (std::abs(q[0] / kRadPerDeg + 70.14) < 0.01 && std::abs(q[1] / kRadPerDeg - 0.59) < 0.01 &&
                    std::abs(q[2] / kRadPerDeg - 90) < 0.01 && std::abs(q[3] / kRadPerDeg + 0.59) < 0.01);
  }
  EXPECT_TRUE(row3) << "the paper's solution 3 is among them";
  // With the roll of solution 3: q5 = -180 deg is outside the AX-12 limits -> exit 4, but printed.
  r = armcalRun("ik --robot phantomx_reactor --deg " + target + " --roll -90 --all", dir);
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.out, "shoulder front, elbow up")) << r.out;
  EXPECT_TRUE(contains(r.out, "shoulder front, elbow down")) << r.out;
  EXPECT_TRUE(contains(r.out, "other 1")) << r.out;
  EXPECT_TRUE(contains(r.err, "unreachable within the joint limits")) << r.err;
  r = armcalRun("ik --robot phantomx_reactor --deg " + target + " --roll -90 --allow-outside-limits --json -", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["solutions"].size(), 2u);
  for (const auto& s : j["solutions"]) {
    EXPECT_LT(s["position_error_m"].get<double>(), 1e-9);
    EXPECT_NEAR(std::abs(s["q"][4].get<double>()), 180 * kRadPerDeg, 1e-6);
  }
}

TEST(CliKinematics, IkHtmNumericAndUnreachable) {
  const auto dir = armcal::test::scratchDir("ikhtm");
  Eigen::VectorXd q(5);
  q << 0.3, 0.4, 0.5, -0.6, 0.7;
  const armcal::Pose T = armcal::forwardKinematics(armcal::phantomxReactor(), q);
  std::ostringstream htm;
  htm.precision(17);
  for (int k = 0; k < 16; ++k) htm << T.matrix()(k / 4, k % 4) << " ";
  for (const std::string extra : {"", " --numeric"}) {
    CmdResult r = armcalRun("ik --htm " + htm.str() + "--json -" + extra, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    bool found = false;
    for (const auto& s : j["solutions"]) {
      double d = 0;
      for (int i = 0; i < 5; ++i) d = std::max(d, std::abs(s["q"][i].get<double>() - q[i]));
      found = found || d < 1e-7;
      EXPECT_LT(s["position_error_m"].get<double>(), 1e-9);
    }
    EXPECT_TRUE(found) << extra << r.out;
  }
  CmdResult r = armcalRun("ik --position 0.5 0.1 0.2 --approach 1 0 0", dir);
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.err, "unreachable: closest pose is 0.2 m")) << r.err;
  r = armcalRun("ik --position 0.5 0.1 0.2 --approach 1 0 0 --numeric", dir);
  EXPECT_EQ(r.code, 5);
  EXPECT_TRUE(contains(r.err, "did not converge")) << r.err;
  r = armcalRun("ik --position 0.1 0.1 --approach 1 0 0", dir);
  EXPECT_EQ(r.code, 2);
  r = armcalRun("ik --position 0.1 nan 0.1 --approach 1 0 0", dir);
  EXPECT_EQ(r.code, 2);
  r = armcalRun("ik --position 0.1 0.1 0.1 --approach 0 0 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--approach")) << r.err;
  r = armcalRun("ik --htm 2 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--htm")) << r.err;
  r = armcalRun("ik --position 0.1 0.1 0.1 --approach 1 0 0 --current 0 0", dir);
  EXPECT_EQ(r.code, 2);
}

TEST(CliKinematics, PlotArmWritesSvgAndPngAndRefusesOverwrite) {
  const auto dir = armcal::test::scratchDir("plot");
  const std::string svg = (dir / "arm.svg").string(), png = (dir / "arm.png").string();
  const std::string args =
      "plot-arm --robot phantomx_reactor --deg -o " + svg + " -o " + png +
      " --q \"-70.14 0.59 90 -0.59 -150\" --q \"-70.14 90 -90 90 -150\" --target 0.0334 -0.1908 0.1834";
  CmdResult r = armcalRun(args, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream s(svg);
  std::stringstream ss;
  ss << s.rdbuf();
  EXPECT_TRUE(contains(ss.str(), "<svg")) << "an SVG document";
  std::ifstream p(png, std::ios::binary);
  char sig[8] = {};
  p.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(png), 5000u);
  r = armcalRun(args, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "exist")) << r.err;
  r = armcalRun(args + " --force --perspective --azimuth-deg 80", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = armcalRun("plot-arm -o " + (dir / "x.jpg").string() + " --q \"0 0 0 0 0\"", dir);
  EXPECT_EQ(r.code, 2);
  r = armcalRun("plot-arm -o " + (dir / "y.svg").string() + " --q \"0 0 zero 0 0\"", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "'zero' is not a number")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "y.svg"));
}

// A DH preset exported as a URDF, then fk/ik/plot-arm/robot export on the URDF: the same FK as the
// preset (to round-off), the chain's links by --base/--tip, clear errors for bad chains.
TEST(CliKinematics, UrdfRobotExportAndUse) {
  const auto dir = armcal::test::scratchDir("urdf_cli");
  const std::string urdf = (dir / "ur5e.urdf").string(), yaml = (dir / "chain.yaml").string();
  CmdResult r = armcalRun("robot export --robot ur5e --urdf " + urdf, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = armcalRun("robot export --robot ur5e --urdf " + urdf, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "already exists")) << r.err;
  r = armcalRun("fk --robot " + urdf + " --json - 0.1 -1.2 1.5 -0.3 1.0 0.4", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  Eigen::VectorXd q(6);
  q << 0.1, -1.2, 1.5, -0.3, 1.0, 0.4;
  const armcal::Pose T = armcal::forwardKinematics(armcal::ur5e(), q);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (int k = 0; k < 16; ++k) EXPECT_NEAR(j["base_T_ee"][k].get<double>(), T.matrix()(k / 4, k % 4), 1e-15);
  // Numeric IK on the URDF chain reaches the pose.
  std::ostringstream htm;
  htm.precision(17);
  for (int k = 0; k < 16; ++k) htm << " " << T.matrix()(k / 4, k % 4);
  r = armcalRun("ik --robot " + urdf + " --json - --htm" + htm.str(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "numeric")) << r.out;
  // A sub-chain by --tip, written as robot YAML (joint origins) and read back by fk.
  r = armcalRun("robot export --robot " + urdf + " --tip link_3 --yaml " + yaml, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = armcalRun("fk --robot " + yaml + " 0.1 -1.2 1.5", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "3 joints, joint origins (URDF)")) << r.out;
  r = armcalRun("plot-arm --robot " + urdf + " -o " + (dir / "ur.svg").string() + " --q \"0.1 -1.2 1.5 -0.3 1.0 0.4\"",
                dir);
  EXPECT_EQ(r.code, 0) << r.err;
  // Bad chains and options.
  r = armcalRun("fk --robot " + urdf + " --tip gripper 0 0 0 0 0 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, urdf + ": no link named 'gripper' (--tip; links:")) << r.err;
  r = armcalRun("fk --robot " + urdf + " --base link_3 --tip link_2 0 0 0 0 0 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "the chain does not connect base 'link_3' and tip 'link_2'")) << r.err;
  r = armcalRun("fk --robot phantomx_reactor --tip tool0 0 0 0 0 0", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--base/--tip: apply to a URDF robot only")) << r.err;
}

TEST(CliKinematics, HelpIsAManual) {
  const auto dir = armcal::test::scratchDir("help");
  for (const std::string cmd : {"fk", "ik", "plot-arm", "robot"}) {
    const CmdResult r = armcalRun(cmd + " --help", dir);
    EXPECT_EQ(r.code, 0);
    EXPECT_TRUE(contains(r.out, "Examples:")) << cmd;
  }
}

}  // namespace
