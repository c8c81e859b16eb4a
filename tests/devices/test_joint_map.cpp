// Joint maps: conversions both ways against the formula written out by hand, the Reactor example,
// round trips through the file format, and strict validation naming file, joint and field.
#include <gtest/gtest.h>

#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/joint_map.hpp"

namespace {

using namespace armcal;
using armcal::units::kRadPerDeg;

const std::string kHead = "format: armcal.joint_map\nformat_version: 1\n";

std::string errorOf(const std::string& yaml) {
  try {
    parseJointMap(yaml, "map.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JointMap, Ax12ConversionBothWays) {
  const JointMap m =
      parseJointMap(kHead +
                        "joints:\n  - {name: waist, id: 1, model: AX-12A, zero_tick: 512, direction: 1}\n"
                        "  - {name: elbow, id: 2, model: AX-12A, zero_tick: 500.5, direction: -1, gear_ratio: 2}\n",
                    "map.yaml");
  ASSERT_EQ(m.size(), 2u);
  const ServoBinding& s = *m.joints[0].servo;
  EXPECT_EQ(s.ticks, 1024);
  EXPECT_DOUBLE_EQ(s.range_deg, 300.0);
  EXPECT_EQ(s.protocol, DynamixelProtocol::kV1);
  EXPECT_EQ(s.table, DynamixelTable::kClassic);
  // 300/1024 degrees per tick; 512 is zero; 1023 is +149.707°, 0 is −150°.
  EXPECT_DOUBLE_EQ(m.toRadians(0, 512), 0.0);
  EXPECT_NEAR(m.toRadians(0, 1023), 511.0 * 300.0 / 1024.0 * kRadPerDeg, 1e-15);
  EXPECT_NEAR(m.toRadians(0, 0), -150.0 * kRadPerDeg, 1e-15);
  // Direction −1, gear 2: q = −(t − 500.5)·(300/1024)°/2.
  EXPECT_NEAR(m.toRadians(1, 600), -(600 - 500.5) * 300.0 / 1024.0 / 2.0 * kRadPerDeg, 1e-15);
  for (double q : {-1.2, -0.3, 0.0, 0.01, 0.9}) {
    for (std::size_t j = 0; j < 2; ++j) EXPECT_NEAR(m.toRadians(j, m.toTicks(j, q)), q, 1e-12) << j << " " << q;
  }
  EXPECT_DOUBLE_EQ(m.servoSpeed(1, 0.5), 1.0);
}

TEST(JointMap, ReactorExampleLoads) {
  const JointMap m = loadJointMap(std::string(ARMCAL_SOURCE_DIR) + "/examples/joint_map_reactor.yaml");
  ASSERT_EQ(m.size(), 5u);
  EXPECT_TRUE(m.allServos());
  EXPECT_EQ(m.joints[1].servo->id, 2);
  EXPECT_EQ(m.joints[1].servo->mirror_id, 3);
  EXPECT_EQ(m.joints[2].servo->mirror_id, 5);
  EXPECT_EQ(m.joints[4].servo->id, 7);
  EXPECT_DOUBLE_EQ(m.joints[0].q_min, -150 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(m.joints[0].servo->mirror_zero_tick, 512);
}

TEST(JointMap, XSeriesAndMxDefaults) {
  const JointMap m =
      parseJointMap(kHead +
                        "protocol: 2\njoints:\n  - {id: 1, model: XL430-W250, zero_tick: 2048, direction: 1}\n"
                        "  - {id: 2, model: MX-28, zero_tick: 2048, direction: 1}\n",
                    "map.yaml");
  EXPECT_EQ(m.joints[0].servo->table, DynamixelTable::kX);
  EXPECT_EQ(m.joints[0].servo->ticks, 4096);
  EXPECT_EQ(m.joints[0].servo->model_number, 1060);
  EXPECT_EQ(m.joints[1].servo->table, DynamixelTable::kX);  // MX(2.0) firmware
  EXPECT_EQ(m.joints[0].name, "q1");
  const JointMap m1 =
      parseJointMap(kHead + "joints:\n  - {id: 1, model: MX-28, zero_tick: 2048, direction: 1}\n", "map.yaml");
  EXPECT_EQ(m1.joints[0].servo->table, DynamixelTable::kClassic);
  EXPECT_EQ(m1.joints[0].servo->ticks, 4096);
  EXPECT_NEAR(m1.toRadians(0, 3072), 90 * kRadPerDeg, 1e-15);
}

TEST(JointMap, FormatRoundTrip) {
  const JointMap a = loadJointMap(std::string(ARMCAL_SOURCE_DIR) + "/examples/joint_map_reactor.yaml");
  const JointMap b = parseJointMap(formatJointMap(a), "again.yaml");
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t j = 0; j < a.size(); ++j) {
    EXPECT_EQ(b.joints[j].name, a.joints[j].name);
    EXPECT_EQ(b.joints[j].servo->id, a.joints[j].servo->id);
    EXPECT_EQ(b.joints[j].servo->mirror_id, a.joints[j].servo->mirror_id);
    EXPECT_DOUBLE_EQ(b.joints[j].q_max, a.joints[j].q_max);
    for (double t : {0.0, 100.0, 777.0}) EXPECT_DOUBLE_EQ(b.toRadians(j, t), a.toRadians(j, t));
  }
  EXPECT_EQ(formatJointMap(b), formatJointMap(a));
}

TEST(JointMap, LineFeedMapsNeedNoServo) {
  const JointMap m =
      parseJointMap(kHead + "joints:\n  - {name: a, limits_deg: [-90, 90]}\n  - {name: b}\n", "map.yaml");
  EXPECT_FALSE(m.allServos());
  EXPECT_FALSE(m.joints[0].servo);
  EXPECT_DOUBLE_EQ(m.joints[0].q_max, 90 * kRadPerDeg);
  EXPECT_EQ(plainJointMap(3).size(), 3u);
}

TEST(JointMap, SetLimitsChecksSizes) {
  JointMap m = plainJointMap(2);
  EXPECT_THROW(m.setLimits({0.0}, {1.0}, "robot.yaml"), InputError);
  EXPECT_THROW(m.setLimits({0.0, 2.0}, {1.0, 1.0}, "robot.yaml"), InputError);
  m.setLimits({-1.0, -2.0}, {1.0, 2.0}, "robot.yaml");
  EXPECT_DOUBLE_EQ(m.joints[1].q_min, -2.0);
}

TEST(JointMap, StrictValidation) {
  const std::string j = "joints:\n  - {name: waist, id: 1, model: AX-12A, zero_tick: 512, direction: 1";
  EXPECT_NE(errorOf(kHead + j + ", speed: 3}\n").find("map.yaml: joints[0]: unknown field 'speed'"), std::string::npos);
  EXPECT_NE(errorOf(kHead + "colour: red\n" + j + "}\n").find("map.yaml: unknown field 'colour'"), std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints:\n  - {name: w, model: AX-12A, zero_tick: 512, direction: 1}\n")
                .find("missing field 'id'"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints:\n  - {id: 1, zero_tick: 512, direction: 1}\n").find("missing field 'model'"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints:\n  - {id: 1, model: AX-12A, zero_tick: 512, direction: 2}\n")
                .find("joints[0] (q1): field 'direction': expected 1 or -1, got 2"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints:\n  - {id: 1, model: AX-12A, zero_tick: 1024, direction: 1}\n")
                .find("'zero_tick': expected 0..1023"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints:\n  - {id: 300, model: AX-12A, zero_tick: 1, direction: 1}\n")
                .find("'id': expected 0..252"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints:\n  - {id: 1, model: AX-12A, zero_tick: 1, direction: 1, gear_ratio: 0}\n")
                .find("gear_ratio"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + "protocol: 2\n" + j + "}\n").find("AX-12A speaks protocol 1.0 only"), std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints:\n  - {id: 1, model: SG90, zero_tick: 1, direction: 1}\n")
                .find("unknown servo model 'SG90'"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + j + "}\n  - {id: 1, model: AX-12A, zero_tick: 512, direction: 1}\n")
                .find("servo id 1 is used twice"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + j + ", mirror_id: 1}\n").find("'mirror_id'"), std::string::npos);
  EXPECT_NE(errorOf(kHead + j + ", limits_deg: [10, -10]}\n").find("lower < upper"), std::string::npos);
  EXPECT_NE(errorOf("format: armcal.joint_map\nformat_version: 2\n" + j + "}\n").find("'format_version': expected 1"),
            std::string::npos);
  EXPECT_NE(errorOf("format: armcal.robot_model\nformat_version: 1\n" + j + "}\n").find("expected 'armcal.joint_map'"),
            std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints: []\n").find("non-empty list"), std::string::npos);
  EXPECT_NE(errorOf(kHead + "joints: [\n").find("YAML syntax error"), std::string::npos);
  EXPECT_THROW(loadJointMap("/nonexistent/map.yaml"), InputError);
}

}  // namespace
