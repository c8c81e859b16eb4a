// armcal/devices/simulated_dynamixel_bus.hpp — Dynamixel servos on a pseudo-terminal, for tests
// and the simulated rig.
//
// SimulatedDynamixelBus opens a pseudo-terminal pair (openpty) and answers, on its own thread,
// the packets a client writes to the slave side exactly as servos on a real bus would: protocol 1.0
// (AX-12A and other classic-table servos; bulk read only for MX models, as on real hardware) or
// protocol 2.0 (X-series table; sync read and bulk read). Clients open `slavePath()` with a real
// SerialPort (termios), so the code path under test is the one that drives a USB2Dynamixel.
//
// Each servo keeps a control-table image: reads return it, writes change it (torque enable, goal
// position, moving speed / profile velocity, status return level, …). With torque on, the present
// position moves towards the goal at the moving speed (0 = the servo's no-load speed, as on an
// AX-12A), and the moving flag is set until it arrives; motion is computed from the steady clock
// whenever the state is looked at, so there is no stepping thread. The bus answers only at its own
// baud rate: the simulator reads the rate the client set on the slave (termios2) and stays silent
// when it differs, as servos do when they receive framing garbage.
//
// Faults on demand: the whole bus silent, one id missing, the next N (or all) status packets of an
// id with a corrupt checksum/CRC, error bits (protocol 1.0 status error byte: overload 0x20,
// overheating 0x04, input voltage 0x01, …; protocol 2.0: Hardware Error Status + alert bit).
// Every accessor is thread-safe; the destructor stops the thread and closes the pty.
//
//   armcal::SimulatedDynamixelBus bus({{1, "AX-12A", 512}, {2, "AX-12A", 300}});
//   auto src = armcal::openJointSource("dynamixel:" + bus.slavePath() + "?baud=1000000", map);
//   bus.setErrorBits(2, 0x20);                 // servo 2 reports an overload from now on
//   double tick = bus.position(1);              // where servo 1 is now (the rig renders from it)
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "armcal/devices/joint_map.hpp"

namespace armcal {

/// One simulated servo.
struct SimulatedServo {
  int id = 1;                    ///< Bus id.
  std::string model = "AX-12A";  ///< Model (servoModelDefaults): table, resolution, speed.
  double position = 512;         ///< Initial present position [ticks].
};

/// Bus-wide settings.
struct SimulatedBusOptions {
  DynamixelProtocol protocol = DynamixelProtocol::kV1;  ///< Protocol every servo speaks.
  int baud = 1000000;                                   ///< The servos' baud rate; other rates get no answer.
  double speed_scale = 1.0;                             ///< Multiplies every speed (> 1 makes tests of moves quicker).
};

/// Simulated servos answering on a pseudo-terminal (see the header comment).
class SimulatedDynamixelBus {
 public:
  /// Opens the pty and starts answering. Throws InputError for a duplicate id or unknown model,
  /// DeviceError when no pty can be opened.
  explicit SimulatedDynamixelBus(std::vector<SimulatedServo> servos, SimulatedBusOptions options = {});
  ~SimulatedDynamixelBus();
  SimulatedDynamixelBus(const SimulatedDynamixelBus&) = delete;
  SimulatedDynamixelBus& operator=(const SimulatedDynamixelBus&) = delete;

  /// Path of the pty slave, e.g. "/dev/pts/7" — what a client opens as its serial port.
  const std::string& slavePath() const;
  /// Bus ids in construction order.
  std::vector<int> ids() const;
  /// Present position of servo `id` [ticks, fractional while moving].
  double position(int id) const;
  /// Present positions of every servo, in construction order.
  std::vector<double> positions() const;
  /// Goal position of servo `id` [ticks].
  int goal(int id) const;
  /// Torque enable of servo `id`.
  bool torque(int id) const;
  /// True while servo `id` moves towards its goal.
  bool moving(int id) const;
  /// Moves servo `id` by hand to `tick` (a user posing the arm; with torque on the goal follows).
  void setPosition(int id, double tick);

  /// Silences the whole bus (no answer to anything) or lets it answer again.
  void setSilent(bool silent);
  /// Removes servo `id` from the bus (it stops answering) or puts it back.
  void setMissing(int id, bool missing);
  /// The next `count` status packets of servo `id` carry a corrupt checksum/CRC (−1: all of them,
  /// 0: none from now on).
  void corruptChecksums(int id, int count);
  /// Error bits of servo `id` from now on (protocol 1.0: the status error byte; protocol 2.0:
  /// Hardware Error Status with the alert bit in the status packets). 0 clears them.
  void setErrorBits(int id, std::uint8_t bits);
  /// Changes the baud rate the servos listen at.
  void setBaud(int baud);
  /// Sets servo `id`'s status return level (0: answers pings only, 1: also reads, 2: everything).
  void setStatusReturnLevel(int id, int level);

  /// Instruction packets received so far with instruction code `instruction` (e.g. 0x82 sync read).
  std::size_t instructionCount(std::uint8_t instruction) const;
  /// Instruction packets with code `instruction` addressed to servo `id` (not broadcasts).
  std::size_t instructionCount(std::uint8_t instruction, int id) const;
  /// Every instruction packet received so far.
  std::size_t packetsReceived() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The servos of `map` (mirror servos included) at the ticks of joint angles `q` [rad]: what a
/// simulated rig puts on its bus. Throws InputError when a joint has no servo or q has the wrong
/// size, or a tick falls outside the servo's range.
std::vector<SimulatedServo> simulatedServos(const JointMap& map, const Eigen::VectorXd& q);

/// The joint angles [rad] the simulated servos of `map` are at now (fractional ticks, i.e. the
/// true arm pose a rig renders, not the quantised reading).
Eigen::VectorXd simulatedJointAngles(const SimulatedDynamixelBus& bus, const JointMap& map);

}  // namespace armcal
