// Robot model: the Table 4 preset, YAML load/save round trips in the file's units, bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

using armcal::units::kRadPerDeg;

std::string errorOf(const std::string& yaml) {
  try {
    robotModelFromYaml(yaml, "bad.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, ReactorPresetIsTable4InSi) {
  const RobotModel m = phantomxReactor();
  ASSERT_EQ(m.dof(), 5);
  EXPECT_DOUBLE_EQ(m.joints[0].b, 0.0382);
  EXPECT_DOUBLE_EQ(m.joints[0].alpha, 90 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(m.joints[1].b, 0.0334);
  EXPECT_DOUBLE_EQ(m.joints[1].a, 0.1452);
  EXPECT_DOUBLE_EQ(m.joints[2].a, 0.1437);
  EXPECT_DOUBLE_EQ(m.joints[3].alpha, 90 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(m.joints[4].b, 0.0471);
  for (const DhJoint& j : m.joints) {
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_DOUBLE_EQ(j.q_max, 150 * kRadPerDeg);
    EXPECT_DOUBLE_EQ(j.q_min, -150 * kRadPerDeg);
  }
  EXPECT_EQ(m.file_units.length, "cm");
  EXPECT_EQ(m.file_units.angle, "deg");
}

TEST(RobotModel, YamlRoundTripKeepsUnitsAndValues) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const RobotFileUnits& units :
       {RobotFileUnits{"cm", "deg"}, RobotFileUnits{"m", "rad"}, RobotFileUnits{"mm", "deg"}}) {
    for (int trial = 0; trial < 20; ++trial) {
      RobotModel m = phantomxReactor();
      m.file_units = units;
      if (trial % 2) m.convention = DhConvention::kModified;
      for (DhJoint& j : m.joints) {
        j.theta_offset += 0.01 * u(rng);
        j.b += 0.001 * u(rng);
        j.a += 0.001 * u(rng);
        j.alpha += 0.01 * u(rng);
      }
      m.joints[2].type = JointType::kPrismatic;
      m.joints[2].q_min = -0.05;
      m.joints[2].q_max = 0.1;
      m.base_T_0.translation() << u(rng), u(rng), u(rng);
      m.base_T_0.linear() = fromRollPitchYaw(u(rng), u(rng), 3 * u(rng));
      m.ee_T_tool.translation() << 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng);
      m.ee_T_tool.linear() = fromRollPitchYaw(u(rng), u(rng), 3 * u(rng));
      const std::string text = robotModelToYaml(m);
      const RobotModel back = robotModelFromYaml(text, "roundtrip.yaml");
      EXPECT_EQ(back.name, m.name);
      EXPECT_EQ(back.convention, m.convention);
      EXPECT_EQ(back.file_units.length, units.length);
      EXPECT_EQ(back.file_units.angle, units.angle);
      ASSERT_EQ(back.dof(), m.dof());
      for (int i = 0; i < m.dof(); ++i) {
        EXPECT_EQ(back.joints[i].type, m.joints[i].type);
        EXPECT_EQ(back.joints[i].name, m.joints[i].name);
        EXPECT_NEAR(back.joints[i].theta_offset, m.joints[i].theta_offset, 1e-15);
        EXPECT_NEAR(back.joints[i].b, m.joints[i].b, 1e-16);
        EXPECT_NEAR(back.joints[i].a, m.joints[i].a, 1e-16);
        EXPECT_NEAR(back.joints[i].alpha, m.joints[i].alpha, 1e-15);
        EXPECT_NEAR(back.joints[i].q_min, m.joints[i].q_min, 1e-15);
        EXPECT_NEAR(back.joints[i].q_max, m.joints[i].q_max, 1e-15);
      }
      EXPECT_NEAR((back.base_T_0.matrix() - m.base_T_0.matrix()).norm(), 0, 1e-15);
      EXPECT_NEAR((back.ee_T_tool.matrix() - m.ee_T_tool.matrix()).norm(), 0, 1e-15);
      // Saving the loaded model gives the same text again.
      EXPECT_EQ(robotModelToYaml(back), text);
    }
  }
}

TEST(RobotModel, PresetWritesTable4InCmDeg) {
  const std::string text = robotModelToYaml(phantomxReactor());
  EXPECT_NE(text.find("units: {length: cm, angle: deg}"), std::string::npos) << text;
  EXPECT_NE(text.find("b: 3.82, a: 0, alpha: 90"), std::string::npos) << text;
  EXPECT_NE(text.find("b: 3.34, a: 14.52, alpha: 0"), std::string::npos) << text;
  EXPECT_NE(text.find("min: -150, max: 150"), std::string::npos) << text;
}

TEST(RobotModel, SaveLoadFileAndRefuseOverwrite) {
  const auto dir = test::scratchDir("robot");
  const auto path = dir / "reactor.yaml";
  saveRobotModel(path, phantomxReactor(), Overwrite::kRefuse);
  EXPECT_THROW(saveRobotModel(path, phantomxReactor(), Overwrite::kRefuse), InputError);
  const RobotModel m = loadRobotModel(path);
  EXPECT_EQ(m.name, "phantomx_reactor");
  EXPECT_NEAR(m.joints[1].a, 0.1452, 1e-16);
  EXPECT_EQ(robotModelByName(path.string()).dof(), 5);
  EXPECT_EQ(robotModelByName("phantomx_reactor").dof(), 5);
  EXPECT_THROW(robotModelByName((dir / "nope.yaml").string()), InputError);
}

TEST(RobotModel, TransformAsTranslationRpyInFileUnits) {
  const RobotModel m = robotModelFromYaml(
      "name: r\nunits: {length: cm, angle: deg}\n"
      "joints:\n  - {b: 10, a: 0, alpha: 0}\n"
      "base_T_0: {translation: [1, 2, 3], rpy: [0, 0, 90]}\n",
      "t.yaml");
  EXPECT_NEAR((m.base_T_0.translation() - Eigen::Vector3d(0.01, 0.02, 0.03)).norm(), 0, 1e-16);
  EXPECT_NEAR((m.base_T_0.linear() - fromRollPitchYaw(0, 0, 90 * kRadPerDeg)).norm(), 0, 1e-15);
  EXPECT_TRUE(m.ee_T_tool.isApprox(Pose::Identity()));
}

TEST(RobotModel, MalformedFilesNameTheField) {
  const std::string head = "name: r\nunits: {length: cm, angle: deg}\n";
  auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  std::string e = errorOf(head + "joints:\n  - {b: abc, a: 0, alpha: 0}\n");
  EXPECT_TRUE(has(e, "bad.yaml: joints[0]: field 'b': expected a number, got 'abc'")) << e;
  e = errorOf(head + "joints:\n  - {b: 1, alpha: 0}\n");
  EXPECT_TRUE(has(e, "joints[0]: missing field 'a'")) << e;
  e = errorOf("name: r\njoints:\n  - {b: 1, a: 0, alpha: 0}\n");
  EXPECT_TRUE(has(e, "missing field 'units'")) << e;
  e = errorOf("name: r\nunits: {length: inch, angle: deg}\njoints:\n  - {b: 1, a: 0, alpha: 0}\n");
  EXPECT_TRUE(has(e, "bad.yaml: units.length: expected m, cm or mm, got 'inch'")) << e;
  e = errorOf(head + "joints: []\n");
  EXPECT_TRUE(has(e, "field 'joints'")) << e;
  e = errorOf(head + "joints:\n  - {type: helical, b: 1, a: 0, alpha: 0}\n");
  EXPECT_TRUE(has(e, "field 'type': expected 'revolute' or 'prismatic', got 'helical'")) << e;
  e = errorOf(head + "joints:\n  - {b: 1, a: 0, alpha: 0, min: 10, max: -10}\n");
  EXPECT_TRUE(has(e, "joints[0]: field 'min' is greater than field 'max'")) << e;
  e = errorOf(head + "joints:\n  - {b: 1, a: 0, alpha: 0, lenght: 3}\n");
  EXPECT_TRUE(has(e, "unknown field 'lenght'")) << e;
  e = errorOf(head + "joints:\n  - {b: .nan, a: 0, alpha: 0}\n");
  EXPECT_TRUE(has(e, "field 'b': expected a finite number")) << e;
  e = errorOf(head + "joints:\n  - {b: 1, a: 0, alpha: 0}\nbase_T_0: {matrix: [1, 0, 0]}\n");
  EXPECT_TRUE(has(e, "field 'base_T_0': field 'matrix': expected 16 numbers, got 3")) << e;
  e = errorOf(head +
              "joints:\n  - {b: 1, a: 0, alpha: 0}\n"
              "ee_T_tool: {matrix: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}\n");
  EXPECT_TRUE(has(e, "ee_T_tool")) << e;
  e = errorOf("format: armcal.camera\n" + head + "joints:\n  - {b: 1, a: 0, alpha: 0}\n");
  EXPECT_TRUE(has(e, "field 'format': expected 'armcal.robot_model'")) << e;
  e = errorOf(head + "joints: [\n");
  EXPECT_TRUE(has(e, "bad.yaml: YAML syntax error at line")) << e;
}

}  // namespace
}  // namespace armcal
