// The `dynamixel:` joint source against the simulated bus on a pseudo-terminal: the client opens
// the pty slave with real termios, so every byte goes through the code that drives a USB2Dynamixel.
// Truth is the simulator's own state (its positions, goals, torque) and the joint map's formula.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/dynamixel_protocol.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/devices/joint_source.hpp"
#include "armcal/devices/simulated_dynamixel_bus.hpp"

namespace {

using namespace armcal;
using armcal::units::kRadPerDeg;

// n AX-12A joints, ids 1..n, zero 512, alternating directions, ±150° limits.
JointMap axMap(int n, const std::string& extra = "") {
  std::string y = "format: armcal.joint_map\nformat_version: 1\nmodel: AX-12A\nprotocol: 1\njoints:\n";
  for (int i = 1; i <= n; ++i)
    y += "  - {name: q" + std::to_string(i) + ", id: " + std::to_string(i) +
         ", zero_tick: 512, direction: " + (i % 2 ? "1" : "-1") + ", limits_deg: [-150, 150]" + (i == 1 ? extra : "") +
         "}\n";
  return parseJointMap(y, "test_map.yaml");
}

// n XL430-W250 joints in protocol 2.0, ids 1..n, zero 2048, direction +1.
JointMap xMap(int n) {
  std::string y = "format: armcal.joint_map\nformat_version: 1\nmodel: XL430-W250\nprotocol: 2\njoints:\n";
  for (int i = 1; i <= n; ++i) y += "  - {id: " + std::to_string(i) + ", zero_tick: 2048, direction: 1}\n";
  return parseJointMap(y, "x.yaml");
}

std::vector<SimulatedServo> xServos(int n, double tick = 2048) {
  std::vector<SimulatedServo> out;
  for (int i = 1; i <= n; ++i) out.push_back({i, "XL430-W250", tick});
  return out;
}

SimulatedBusOptions protocol2() {
  SimulatedBusOptions o;
  o.protocol = DynamixelProtocol::kV2;
  return o;
}

std::vector<SimulatedServo> axServos(const std::vector<double>& ticks, const std::string& model = "AX-12A") {
  std::vector<SimulatedServo> out;
  for (std::size_t i = 0; i < ticks.size(); ++i) out.push_back({static_cast<int>(i + 1), model, ticks[i]});
  return out;
}

std::string spec(const SimulatedDynamixelBus& bus, const std::string& opts = "") {
  return "dynamixel:" + bus.slavePath() + "?baud=1000000" + opts;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DynamixelSource, ReadsPositionsInModelUnitsSequentiallyOnAx) {
  const std::vector<double> ticks = {512, 300, 1000, 0, 700};
  SimulatedDynamixelBus bus(axServos(ticks));
  const JointMap map = axMap(5);
  auto src = openJointSource(spec(bus), map);
  EXPECT_EQ(src->jointCount(), 5u);
  EXPECT_NE(src->description().find("one read per servo"), std::string::npos) << src->description();
  const std::size_t reads_before = bus.instructionCount(dxl::kRead);
  const JointReading r = src->read();
  EXPECT_EQ(bus.instructionCount(dxl::kRead) - reads_before, 5u);  // AX: no sync/bulk read
  ASSERT_EQ(r.q.size(), 5);
  for (int j = 0; j < 5; ++j) {
    const double dir = j % 2 ? -1 : 1;
    EXPECT_NEAR(r.q[j], dir * (ticks[j] - 512) * 300.0 / 1024 * kRadPerDeg, 1e-12) << j;
    EXPECT_EQ(r.ticks[j], static_cast<std::int64_t>(ticks[j]));
  }
  EXPECT_FALSE(r.moving);
  EXPECT_TRUE(r.faults.empty());
}

TEST(DynamixelSource, MovesToGoalsAtTheSetSpeedAndReportsMoving) {
  SimulatedBusOptions o;
  o.speed_scale = 4.0;  // quicker test; the speed is checked against the same scale
  SimulatedDynamixelBus bus(axServos({512, 512}), o);
  auto drv = openJointDriver(spec(bus), axMap(2));
  drv->setTorque(true);
  EXPECT_TRUE(bus.torque(1));
  EXPECT_TRUE(bus.torque(2));
  Eigen::VectorXd goal(2);
  goal << 30 * kRadPerDeg, -20 * kRadPerDeg;
  const double speed = 20 * kRadPerDeg;  // rad/s at the joint
  drv->moveTo(goal, speed);
  // Goals in ticks: the inverse of the map (joint 2 turns the other way).
  EXPECT_EQ(bus.goal(1), std::lround(512 + 30.0 * 1024 / 300));
  EXPECT_EQ(bus.goal(2), std::lround(512 + 20.0 * 1024 / 300));
  const auto t0 = std::chrono::steady_clock::now();
  JointReading r = drv->read();
  EXPECT_TRUE(r.moving);
  while (r.moving && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5)) r = drv->read();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.moving);
  EXPECT_NEAR(r.q[0], goal[0], 0.5 * 300.0 / 1024 * kRadPerDeg);
  EXPECT_NEAR(r.q[1], goal[1], 0.5 * 300.0 / 1024 * kRadPerDeg);
  // 30° at the speed register's value round(20°/s in rpm / 0.111) × 0.111 rpm × 4 (scale).
  const double rpm = std::round(20.0 / 6.0 / 0.111) * 0.111 * 4.0;
  const double expected_s = (std::lround(512 + 30.0 * 1024 / 300) - 512) / (rpm / 60.0 * 1024 * 360 / 300);
  EXPECT_GT(took, 0.8 * expected_s);
  drv->setTorque(false);
  EXPECT_FALSE(bus.torque(1));
}

TEST(DynamixelSource, Protocol2UsesOneSyncReadPerReading) {
  SimulatedBusOptions o;
  o.protocol = DynamixelProtocol::kV2;
  SimulatedDynamixelBus bus({{1, "XL430-W250", 2048}, {2, "XL430-W250", 1000}, {3, "XL430-W250", 3000}}, o);
  const JointMap map = parseJointMap(
      "format: armcal.joint_map\nformat_version: 1\nmodel: XL430-W250\nprotocol: 2\njoints:\n"
      "  - {id: 1, zero_tick: 2048, direction: 1}\n  - {id: 2, zero_tick: 2048, direction: 1}\n"
      "  - {id: 3, zero_tick: 2048, direction: -1, gear_ratio: 2}\n",
      "x.yaml");
  auto src = openJointSource(spec(bus, "&protocol=2"), map);
  const std::size_t before = bus.instructionCount(dxl::kSyncRead);
  const JointReading r = src->read();
  EXPECT_EQ(bus.instructionCount(dxl::kSyncRead) - before, 1u);
  EXPECT_NEAR(r.q[0], 0.0, 1e-12);
  EXPECT_NEAR(r.q[1], (1000.0 - 2048) * 360 / 4096 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(r.q[2], -(3000.0 - 2048) * 360 / 4096 * kRadPerDeg / 2, 1e-12);
}

TEST(DynamixelSource, XSeriesMovesWithProfileVelocity) {
  SimulatedBusOptions o = protocol2();
  o.speed_scale = 4.0;
  SimulatedDynamixelBus bus(xServos(2), o);
  auto drv = openJointDriver(spec(bus), xMap(2));
  drv->setTorque(true);
  Eigen::VectorXd goal(2);
  goal << -45 * kRadPerDeg, 20 * kRadPerDeg;
  drv->moveTo(goal, 60 * kRadPerDeg);
  EXPECT_EQ(bus.goal(1), std::lround(2048 - 45 * 4096 / 360.0));
  EXPECT_EQ(bus.goal(2), std::lround(2048 + 20 * 4096 / 360.0));
  JointReading r = drv->read();
  EXPECT_TRUE(r.moving);
  const auto t0 = std::chrono::steady_clock::now();
  while (r.moving && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5)) r = drv->read();
  EXPECT_FALSE(r.moving);
  EXPECT_NEAR(r.q[0], goal[0], 0.5 * 360.0 / 4096 * kRadPerDeg);
  EXPECT_NEAR(r.q[1], goal[1], 0.5 * 360.0 / 4096 * kRadPerDeg);
}

TEST(DynamixelSource, StatusReturnLevels) {
  SimulatedBusOptions o;
  o.speed_scale = 20;
  SimulatedDynamixelBus bus(axServos({512, 512}), o);
  bus.setStatusReturnLevel(2, 1);  // answers reads, not writes: armcal must not wait for an ack
  {
    auto drv = openJointDriver(spec(bus, "&timeout_ms=40"), axMap(2));
    drv->setTorque(true);
    Eigen::VectorXd q(2);
    q << 5 * kRadPerDeg, 5 * kRadPerDeg;
    for (int i = 0; i < 400 && !bus.torque(2); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(bus.torque(2));  // the unacknowledged torque write has arrived
    const std::size_t writes_before = bus.instructionCount(dxl::kWrite, 2);
    drv->moveTo(q, 1.0);
    // Nothing waits for the unacknowledged write: give the simulator's thread a moment to apply it.
    const auto t0 = std::chrono::steady_clock::now();
    while (bus.goal(2) == 512 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_EQ(bus.instructionCount(dxl::kWrite, 2) - writes_before, 1u);  // no wait, so no retry
    EXPECT_EQ(bus.goal(2), std::lround(512 - 5 * 1024 / 300.0));
  }
  bus.setStatusReturnLevel(2, 0);  // pings only: reads get no answer
  const std::string e = errorOf([&] { openJointSource(spec(bus, "&timeout_ms=40"), axMap(2)); });
  EXPECT_NE(e.find("servo 2 did not answer (reading the model number"), std::string::npos) << e;
  EXPECT_NE(e.find("status return level 0?"), std::string::npos) << e;
}

TEST(DynamixelSource, MxInProtocol1UsesOneBulkRead) {
  SimulatedDynamixelBus bus({{1, "MX-28", 2048}, {2, "MX-28", 100}});
  const JointMap map = parseJointMap(
      "format: armcal.joint_map\nformat_version: 1\nmodel: MX-28\njoints:\n"
      "  - {id: 1, zero_tick: 2048, direction: 1}\n  - {id: 2, zero_tick: 2048, direction: 1}\n",
      "mx.yaml");
  auto src = openJointSource(spec(bus), map);
  const std::size_t before = bus.instructionCount(dxl::kBulkRead);
  const JointReading r = src->read();
  EXPECT_EQ(bus.instructionCount(dxl::kBulkRead) - before, 1u);
  EXPECT_NEAR(r.q[1], (100.0 - 2048) * 360 / 4096 * kRadPerDeg, 1e-12);
  // A bulk read on AX servos is refused up front (they do not answer it).
  SimulatedDynamixelBus ax(axServos({512}));
  EXPECT_NE(errorOf([&] { openJointSource(spec(ax, "&read=bulk"), axMap(1)); }).find("AX servos do not answer"),
            std::string::npos);
}

TEST(DynamixelSource, SilentBusIsAClearError) {
  SimulatedDynamixelBus bus(axServos({512, 512}));
  bus.setSilent(true);
  const std::string e = errorOf([&] { openJointSource(spec(bus, "&timeout_ms=40"), axMap(2)); });
  EXPECT_NE(e.find(bus.slavePath()), std::string::npos) << e;
  EXPECT_NE(e.find("no servo answered"), std::string::npos) << e;
  EXPECT_NE(e.find("expected servos 1 2"), std::string::npos) << e;
  EXPECT_NE(e.find("answered at none of"), std::string::npos) << e;
}

TEST(DynamixelSource, WrongBaudIsDiagnosed) {
  SimulatedBusOptions o;
  o.baud = 57600;
  SimulatedDynamixelBus bus(axServos({512}), o);
  const std::string e = errorOf([&] { openJointSource(spec(bus, "&timeout_ms=40"), axMap(1)); });
  EXPECT_NE(e.find("1000000 baud"), std::string::npos) << e;
  EXPECT_NE(e.find("servo 1 answers at 57600 baud"), std::string::npos) << e;
  EXPECT_NE(e.find("use baud=57600"), std::string::npos) << e;
  // At the right rate it opens.
  EXPECT_NO_THROW(openJointSource("dynamixel:" + bus.slavePath() + "?baud=57600", axMap(1)));
}

TEST(DynamixelSource, WrongProtocolIsDiagnosed) {
  SimulatedBusOptions o;
  o.protocol = DynamixelProtocol::kV2;
  SimulatedDynamixelBus bus({{1, "XL430-W250", 2048}}, o);
  const JointMap map = parseJointMap(
      "format: armcal.joint_map\nformat_version: 1\nmodel: XL430-W250\nprotocol: 1\njoints:\n"
      "  - {id: 1, zero_tick: 2048, direction: 1}\n",
      "x1.yaml");
  const std::string e = errorOf([&] { openJointSource(spec(bus, "&timeout_ms=40"), map); });
  EXPECT_NE(e.find("answers at 1000000 baud with protocol 2.0"), std::string::npos) << e;
}

TEST(DynamixelSource, MissingServoIsNamed) {
  SimulatedDynamixelBus bus(axServos({512, 512, 512}));
  bus.setMissing(2, true);
  const std::string e = errorOf([&] { openJointSource(spec(bus, "&timeout_ms=40"), axMap(3)); });
  EXPECT_NE(e.find("servo 2 did not answer a ping"), std::string::npos) << e;
  EXPECT_NE(e.find("servos 1 3 did"), std::string::npos) << e;
  // Missing after opening: the read names it.
  bus.setMissing(2, false);
  auto src = openJointSource(spec(bus, "&timeout_ms=40"), axMap(3));
  bus.setMissing(3, true);
  const std::string e2 = errorOf([&] { src->read(); });
  EXPECT_NE(e2.find("servo 3 did not answer"), std::string::npos) << e2;
  EXPECT_NE(e2.find("3 tries"), std::string::npos) << e2;
}

TEST(DynamixelSource, MissingServoInASyncReadIsNamed) {
  SimulatedDynamixelBus bus(xServos(3), protocol2());
  auto src = openJointSource(spec(bus, "&timeout_ms=40"), xMap(3));
  bus.setMissing(2, true);
  const std::string e = errorOf([&] { src->read(); });
  EXPECT_NE(e.find("servo 2 did not answer"), std::string::npos) << e;
  EXPECT_NE(e.find("sync read"), std::string::npos) << e;
}

TEST(DynamixelSource, ChecksumErrorsAreRetriedThenReported) {
  SimulatedDynamixelBus bus(axServos({512, 600}));
  auto src = openJointSource(spec(bus, "&timeout_ms=40"), axMap(2));
  bus.corruptChecksums(2, 1);  // one corrupt answer: the retry succeeds
  const JointReading r = src->read();
  EXPECT_EQ(r.ticks[1], 600);
  bus.corruptChecksums(2, -1);  // always corrupt: a clear error
  const std::string e = errorOf([&] { src->read(); });
  EXPECT_NE(e.find("servo 2: status packet with a bad checksum"), std::string::npos) << e;
  EXPECT_NE(e.find("every one of 3 tries"), std::string::npos) << e;
  // Protocol 2.0: the CRC.
  SimulatedDynamixelBus bus2(xServos(1), protocol2());
  const JointMap map2 = xMap(1);
  auto src2 = openJointSource("dynamixel:" + bus2.slavePath() + "?timeout_ms=40", map2);
  bus2.corruptChecksums(1, -1);
  const std::string e2 = errorOf([&] { src2->read(); });
  EXPECT_NE(e2.find("bad CRC"), std::string::npos) << e2;
}

TEST(DynamixelSource, ErrorBitsAreFaults) {
  SimulatedDynamixelBus bus(axServos({512, 512}));
  const JointMap map = axMap(2);
  {
    JointSourceOptions report;
    report.faults = FaultPolicy::kReport;
    auto live = openJointSource(spec(bus), map, report);
    bus.setErrorBits(2, 0x24);  // overload + overheating
    const JointReading r = live->read();
    ASSERT_EQ(r.faults.size(), 2u);
    EXPECT_NE(r.faults[1].find("overload"), std::string::npos);
  }
  auto strict = openJointSource(spec(bus), map);  // the port is free again (one owner at a time)
  const std::string e = errorOf([&] { strict->read(); });
  EXPECT_NE(e.find("servo 2 (joint 2 'q2'): overheating error"), std::string::npos) << e;
  EXPECT_NE(e.find("servo 2 (joint 2 'q2'): overload error"), std::string::npos) << e;
  bus.setErrorBits(2, 0);
  EXPECT_TRUE(strict->read().faults.empty());
  // A second owner of the port is refused, naming it.
  EXPECT_NE(errorOf([&] { openJointSource(spec(bus), map); }).find("already open"), std::string::npos);
  // Protocol 2.0: the alert bit leads to Hardware Error Status.
  SimulatedDynamixelBus bus2(xServos(1), protocol2());
  const JointMap map2 = xMap(1);
  auto src2 = openJointSource("dynamixel:" + bus2.slavePath(), map2);
  bus2.setErrorBits(1, 0x01);
  const std::string e2 = errorOf([&] { src2->read(); });
  EXPECT_NE(e2.find("servo 1 (joint 1 'q1'): input voltage error"), std::string::npos) << e2;
}

TEST(DynamixelSource, ReadingsOutsideTheLimitsAreFaults) {
  SimulatedDynamixelBus bus(axServos({512}));
  JointMap map = axMap(1);
  map.setLimits({-10 * kRadPerDeg}, {10 * kRadPerDeg}, "robot model");
  auto src = openJointSource(spec(bus), map);
  EXPECT_TRUE(src->read().faults.empty());
  bus.setPosition(1, 512 + 20 * 1024 / 300.0);
  const std::string e = errorOf([&] { src->read(); });
  EXPECT_NE(e.find("joint 1 'q1' (servo 1): 19.92°"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the joint limits [-10.00°, 10.00°]"), std::string::npos) << e;
  // moveTo refuses goals outside the limits.
  src.reset();
  auto drv = openJointDriver(spec(bus), map);
  Eigen::VectorXd q(1);
  q << 15 * kRadPerDeg;
  EXPECT_THROW(drv->moveTo(q, 0.5), InputError);
}

TEST(DynamixelSource, MirroredServosGetMirroredGoalsAndAreCompared) {
  SimulatedBusOptions o;
  o.speed_scale = 20;
  SimulatedDynamixelBus bus({{1, "AX-12A", 512}, {2, "AX-12A", 512}}, o);
  const JointMap map = parseJointMap(
      "format: armcal.joint_map\nformat_version: 1\nmodel: AX-12A\njoints:\n"
      "  - {id: 1, mirror_id: 2, zero_tick: 512, direction: 1}\n",
      "m.yaml");
  auto drv = openJointDriver(spec(bus), map);
  drv->setTorque(true);
  Eigen::VectorXd q(1);
  q << 10 * kRadPerDeg;
  drv->moveTo(q, 1.0);
  EXPECT_EQ(bus.goal(1), std::lround(512 + 10 * 1024 / 300.0));
  EXPECT_EQ(bus.goal(2), std::lround(512 - 10 * 1024 / 300.0));
  drv->setTorque(false);
  bus.setPosition(2, 700);  // a slipped horn
  const std::string e = errorOf([&] { drv->read(); });
  EXPECT_NE(e.find("mirror servo 2 is at tick 700"), std::string::npos) << e;
}

TEST(DynamixelSource, RigHelpersPutTheMapsServosOnTheBus) {
  const JointMap map = loadJointMap(std::string(ARMCAL_SOURCE_DIR) + "/examples/joint_map_reactor.yaml");
  Eigen::VectorXd q(5);
  q << 10 * kRadPerDeg, -35 * kRadPerDeg, 80 * kRadPerDeg, 0.3, -1.0;
  const auto servos = simulatedServos(map, q);
  ASSERT_EQ(servos.size(), 7u);  // 5 joints, 2 mirrored pairs
  SimulatedDynamixelBus bus(servos);
  EXPECT_LT((simulatedJointAngles(bus, map) - q).cwiseAbs().maxCoeff(), 1e-12);
  auto src = openJointSource(spec(bus), map);
  const JointReading r = src->read();  // quantised to whole ticks: within half a tick
  EXPECT_LT((r.q - q).cwiseAbs().maxCoeff(), 0.5 * 300.0 / 1024 * kRadPerDeg + 1e-12);
  EXPECT_TRUE(r.faults.empty());
  q[0] = 200 * kRadPerDeg;
  EXPECT_THROW(simulatedServos(map, q), InputError);
}

TEST(DynamixelSource, ModelNumberMismatchIsNamed) {
  SimulatedDynamixelBus bus({{1, "MX-28", 2048}});
  const std::string e = errorOf([&] { openJointSource(spec(bus), axMap(1)); });
  EXPECT_NE(e.find("servo 1 (joint 1 'q1') reports model number 29"), std::string::npos) << e;
  EXPECT_NE(e.find("says AX-12A (model number 12)"), std::string::npos) << e;
}

TEST(DynamixelSource, ArbotixStyleSpecAt115200Baud) {
  // The ArbotiX-M spec of docs/devices.md: 115200 baud on the USB side, longer timeout, open delay.
  SimulatedBusOptions o;
  o.baud = 115200;
  SimulatedDynamixelBus bus(axServos({512, 400, 600}), o);
  const auto t0 = std::chrono::steady_clock::now();
  auto src =
      openJointSource("dynamixel:" + bus.slavePath() + "?baud=115200&timeout_ms=100&open_delay_ms=200", axMap(3));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(200));
  EXPECT_NE(src->description().find("115200 baud"), std::string::npos);
  EXPECT_EQ(src->read().ticks, (std::vector<std::int64_t>{512, 400, 600}));
}

TEST(DynamixelSource, SpecErrors) {
  const JointMap map = axMap(1);
  EXPECT_NE(errorOf([&] { openJointSource("dynamixel:", map); }).find("expected a serial port"), std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("dynamixel:/dev/null?baud=12", map); }).find("option 'baud'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("dynamixel:/dev/null?speed=1", map); }).find("unknown option 'speed'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("dynamixel:/dev/null?protocol=2", map); }).find("declares protocol 1.0"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("dynamixel:/nonexistent/tty", map); }).find("/nonexistent/tty: cannot open"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("dynamixel:/dev/null", map); }).find("not a serial port"), std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("serial:/dev/ttyUSB0", map); }).find("expected dynamixel:"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { openJointDriver("lines:-", map); }).find("cannot move the arm"), std::string::npos);
}

}  // namespace
