// armcal/devices/dynamixel_joint_source.hpp — the arm's joints read and driven through Dynamixel
// servos (the `dynamixel:` joint source).
//
// Opening the source (openDynamixelSource, or openJointSource with a `dynamixel:` spec) opens the
// port, waits `open_delay_ms`, pings every servo of the joint map (mirror servos included), reads
// each servo's model number (checked against the map where the model number is known) and status
// return level, and chooses how to read:
//
//   * protocol 2.0: one SYNC READ of the block holding moving flag and present position for all
//     servos (one instruction packet, one status packet per servo);
//   * protocol 1.0 with only MX servos: one BULK READ (MX servos support it);
//   * protocol 1.0 with any AX servo: one READ per servo, in map order — AX-12A/AX-18A servos have
//     neither sync read nor bulk read. At 1 Mbps and the AX default return delay (500 µs) five
//     servos take about 4 ms.
//
// When nobody answers the pings the source probes the other common baud rates and the other
// protocol with the first servo id, and the error says where the servo was found ("servo 1
// answers at 57600 baud: use baud=57600"), or that it was found nowhere.
//
// A reading converts ticks with the map, reports the moving flag, and collects faults: servo error
// bits (protocol 1.0 status error byte; protocol 2.0 alert bit, then Hardware Error Status),
// readings outside the joint limits, mirrored servos that disagree.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "armcal/devices/joint_map.hpp"
#include "armcal/devices/joint_source.hpp"

namespace armcal {

/// How a Dynamixel source reads all servos.
enum class DynamixelReadMode {
  kAuto,        ///< Sync read (protocol 2.0), bulk read (protocol 1.0, all MX), else sequential.
  kSequential,  ///< One READ per servo.
  kBulk,        ///< One BULK READ (protocol 1.0: MX servos only; protocol 2.0).
  kSync,        ///< One SYNC READ (protocol 2.0 only).
};

/// Options of a `dynamixel:` source (the spec's query parameters, see joint_source.hpp).
struct DynamixelSourceOptions {
  std::string port;                                   ///< Serial port path.
  int baud = 1000000;                                 ///< Bus baud rate [bit/s].
  std::optional<DynamixelProtocol> protocol;          ///< Protocol; default: the map's.
  int timeout_ms = 50;                                ///< Status packet timeout [ms].
  int retries = 2;                                    ///< Retries per transaction.
  DynamixelReadMode read = DynamixelReadMode::kAuto;  ///< Read strategy.
  int open_delay_ms = 0;                              ///< Wait after opening the port [ms].
  bool probe = true;                                  ///< Probe other rates/protocol when nobody answers.
};

/// Opens the servos of `map` on the bus of `options` (see the header comment).
/// Throws InputError (bad options, map without servos, mixed protocols) or DeviceError.
std::unique_ptr<JointDriver> openDynamixelSource(const DynamixelSourceOptions& options, const JointMap& map,
                                                 const JointSourceOptions& source_options = {});

/// Parses the part of a `dynamixel:` spec after the scheme, e.g.
/// "/dev/ttyUSB0?baud=1000000&protocol=1"; throws InputError naming the spec and the option.
DynamixelSourceOptions parseDynamixelSpec(const std::string& rest, const std::string& spec);

}  // namespace armcal
