// armcal/devices/joint_source.hpp — where joint readings come from: servos on a bus, or a line feed.
//
// A JointSource delivers readings of the arm's joints in the robot model's convention (radians,
// one value per model joint, converted through a JointMap). A JointDriver is a source that can
// also move the arm (Dynamixel servos): torque on/off and goal positions at a joint speed.
//
// `openJointSource(spec, map)` decides from `spec` what to open:
//   * `dynamixel:/dev/ttyUSB0?baud=1000000&protocol=1` — Dynamixel servos on a serial port
//     (USB2Dynamixel, U2D2, or an ArbotiX-M running a Dynamixel pass-through sketch). Options:
//       baud=57600…3000000 [1000000]; protocol=1|2 [from the map]; timeout_ms [50] (per status
//       packet); retries [2] (per transaction, after a timeout or a corrupt packet);
//       read=auto|sequential|bulk|sync [auto: protocol 2 → one sync read, protocol 1 → one
//       bulk read when every servo is an MX, else one read per servo, as AX servos have neither];
//       open_delay_ms [0] (wait after opening, e.g. 2000 for an ArbotiX-M whose port open resets
//       it); probe=0|1 [1] (when nobody answers, look for the servos at other baud rates and
//       with the other protocol, and say where they answer). docs/devices.md says how to use an
//       ArbotiX-M (baud=115200, timeout_ms=100, open_delay_ms=2000).
//     Opening pings every servo of the map and fails naming the port, the servo id and what was
//     expected when one does not answer (wrong baud, missing servo, wrong protocol).
//   * `lines:-` (standard input), `lines:FILE`, `lines:tcp://127.0.0.1:PORT` — a text feed, one
//     reading per line `t q1 … qn` (line_feed.hpp); option `?units=deg|rad` unless the feed
//     declares them in a `# units: deg` header line; over TCP armcal connects as a client.
//
// `read()` returns one reading. Communication failures (no answer, checksum/CRC errors after the
// retries, a malformed line, the feed ending) throw DeviceError naming the port or feed, the servo
// id or line number, and what was expected. Servo error bits (overload, overheating, input
// voltage, angle limit, …) and readings outside the map's joint limits are *faults*: with
// FaultPolicy::kThrow (the default) `read()` throws DeviceError listing them; with kReport it
// returns the reading with `faults` filled, so a live display (`armcal joints`) can show them.
//
//   armcal::JointMap map = armcal::loadJointMap("reactor_joints.yaml");
//   auto src = armcal::openJointSource("dynamixel:/dev/ttyUSB0?baud=1000000", map);
//   armcal::JointReading r = src->read();           // r.q in radians, model convention
//   if (auto* arm = dynamic_cast<armcal::JointDriver*>(src.get())) arm->moveTo(q_goal, 0.5);
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/devices/joint_map.hpp"

namespace armcal {

/// One reading of every joint.
struct JointReading {
  Eigen::VectorXd q;                ///< Joint angles [rad], model convention, size = joints.
  double timestamp_s = 0;           ///< Time of the reading [s]: steady clock since the source
                                    ///< opened (servos) or the feed's own `t` (line feeds).
  bool moving = false;              ///< True when any servo reports its moving flag (line feeds:
                                    ///< false; settle detection then uses the values).
  std::vector<std::string> faults;  ///< Faults of this reading, each naming port/feed, servo id
                                    ///< or joint and the fault (empty when none).
  std::vector<std::int64_t> ticks;  ///< Raw servo positions, one per joint (empty: line feeds).
  std::vector<bool> joint_moving;   ///< Moving flag per joint (empty: line feeds).
};

/// What read() does with faults (servo error bits, readings outside the joint limits).
enum class FaultPolicy {
  kThrow,   ///< read() throws DeviceError listing the faults (default: capture must not go on).
  kReport,  ///< read() returns the reading with `faults` filled (live displays).
};

/// Options of openJointSource.
struct JointSourceOptions {
  FaultPolicy faults = FaultPolicy::kThrow;  ///< See FaultPolicy.
  /// Polled (at least every 100 ms) while a source waits for data; when it returns true the wait
  /// ends with JointSourceCancelled (e.g. the CLI passes its Ctrl-C flag). Empty: never.
  std::function<bool()> cancelled;
};

/// A wait for joint data was cancelled through JointSourceOptions::cancelled (exit code 130).
class JointSourceCancelled : public Error {
 public:
  explicit JointSourceCancelled(const std::string& message) : Error(message, ExitCode::kInterrupted) {}
};

/// A source of joint readings (see the header comment). Use one source from one thread at a time.
class JointSource {
 public:
  virtual ~JointSource();
  /// Reads every joint once. Throws DeviceError (naming port/feed, servo id or line, expectation).
  virtual JointReading read() = 0;
  /// Number of joints of each reading (= the map's size).
  virtual std::size_t jointCount() const = 0;
  /// E.g. "Dynamixel protocol 1.0 on /dev/ttyUSB0 at 1000000 baud, servos 1 2 3 4 5".
  virtual std::string description() const = 0;
};

/// A joint source that can move the arm (Dynamixel servos).
class JointDriver : public JointSource {
 public:
  /// Switches every servo's torque on or off. Throws DeviceError naming the servo that failed.
  virtual void setTorque(bool on) = 0;
  /// Sends goal positions `q` [rad, model convention] to be reached at joint speed `speed_rad_s`
  /// (> 0; every joint moves at most this fast). Does not wait: poll read().moving. Throws
  /// InputError when `q` has the wrong size, is outside the joint limits or the servo's range, or
  /// the speed is not positive; DeviceError when a servo does not acknowledge.
  virtual void moveTo(const Eigen::VectorXd& q, double speed_rad_s) = 0;
};

/// Opens a joint source from `spec` (see the header comment) with readings converted by `map`.
/// Throws InputError for a malformed spec or a map that does not fit it (a Dynamixel source needs
/// a servo on every joint) and DeviceError when the device does not open or answer.
std::unique_ptr<JointSource> openJointSource(const std::string& spec, const JointMap& map,
                                             const JointSourceOptions& options = {});

/// Like openJointSource, but the spec must name a source that can move the arm (`dynamixel:`);
/// throws InputError otherwise.
std::unique_ptr<JointDriver> openJointDriver(const std::string& spec, const JointMap& map,
                                             const JointSourceOptions& options = {});

}  // namespace armcal
