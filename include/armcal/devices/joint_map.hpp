// armcal/devices/joint_map.hpp — how servo ticks become the robot model's joint angles.
//
// A servo reports an integer position ("ticks"); the robot model wants radians in its own
// convention (zero where the DH table has θ = θ_offset, positive about the joint's z axis). A
// JointMap says, per joint of the model and in the model's order:
//
//   * which servo drives it: `id` on the bus, `model` (AX-12A, MX-28, XL430-W250, …: the control
//     table and the default resolution), `protocol` (Dynamixel 1.0 or 2.0);
//   * the resolution: `ticks` positions span `range_deg` degrees (AX-12A: 1024 over 300°, so one
//     tick is 300/1024 = 0.293°; X series: 4096 over 360°);
//   * `zero_tick`: the (possibly fractional) tick at which the model's joint angle is 0;
//   * `direction`: +1 when increasing ticks turn the joint positively about its z axis, else −1;
//   * `gear_ratio`: servo turns per joint turn (1 for a direct drive);
//   * optional `limits_deg`: the model's joint range; a reading outside it is a fault;
//   * optional `mirror_id` (+ `mirror_zero_tick`): a second servo on the same joint mounted the
//     other way round (the Reactor's dual shoulder and elbow servos). It gets the mirrored goals
//     and the same torque; a reading where the two disagree by more than `mirror_tolerance_ticks`
//     is a fault.
//
//   q = direction · (tick − zero_tick) · (range_deg / ticks) · (π / 180) / gear_ratio     [rad]
//   tick = zero_tick + direction · q · gear_ratio · (ticks / range_deg) · (180 / π)      (goals)
//
// A joint may also have no servo at all (only `name` and `limits_deg`): such a map serves line
// feeds (line_feed.hpp), whose readings are already in the model's convention.
//
// The file format is `armcal.joint_map` version 1 (docs/formats/joint_map.md); loading refuses
// unknown fields, missing fields and out-of-range values with a message naming the file, the joint
// and the field. examples/joint_map_reactor.yaml is the PhantomX Reactor's map.
//
//   armcal::JointMap map = armcal::loadJointMap("reactor_joints.yaml");
//   double q1 = map.toRadians(0, 512);        // joint 0 at tick 512 → its model angle [rad]
//   double goal = map.toTicks(0, 0.25);       // inverse (fractional; the driver rounds)
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace armcal {

/// Dynamixel communication protocol of a servo.
enum class DynamixelProtocol {
  kV1 = 1,  ///< Protocol 1.0: AX, RX, MX with protocol-1 firmware; checksum = ~sum.
  kV2 = 2,  ///< Protocol 2.0: X series, MX with protocol-2 firmware; CRC-16 (poly 0x8005).
};

/// Which control-table layout a servo has (addresses of position, goal, torque, …).
enum class DynamixelTable {
  kClassic,  ///< AX-12A/AX-18A/MX (protocol-1 firmware): goal 30, present position 36, moving 46.
  kX,        ///< X series and MX (protocol-2 firmware): goal 116, present position 132, moving 122.
};

/// The servo that drives one joint.
struct ServoBinding {
  int id = 1;                                           ///< Bus id (0–252).
  std::string model = "AX-12A";                         ///< Servo model as written in the file, e.g. "AX-12A".
  DynamixelProtocol protocol = DynamixelProtocol::kV1;  ///< Protocol the servo answers.
  DynamixelTable table = DynamixelTable::kClassic;      ///< Control table (from model + protocol).
  int ticks = 1024;                                     ///< Number of positions spanning `range_deg` (AX-12A: 1024).
  double range_deg = 300.0;                             ///< Angle spanned by `ticks` positions [deg] (AX-12A: 300).
  double zero_tick = 512.0;                             ///< Tick at which the model's joint angle is 0.
  int direction = 1;                                    ///< +1 or −1: sign of d(q)/d(tick).
  double gear_ratio = 1.0;                              ///< Servo turns per joint turn (> 0).
  int mirror_id = -1;                                   ///< Id of a second servo driving the same joint, mounted
                                                        ///< mirrored (the Reactor's shoulder and elbow), or −1.
  double mirror_zero_tick = 512.0;                      ///< The mirror servo's tick at q = 0; it turns the opposite
                                                        ///< way: tick' = mirror_zero_tick − (tick − zero_tick).
  double mirror_tolerance_ticks = 8;                    ///< Largest disagreement of the mirrored pair [ticks].
  // Derived from `model` (not written in the file):
  int model_number = 12;          ///< Model number the servo reports at address 0 (0 = unchecked).
  double speed_unit_rpm = 0.111;  ///< Unit of the moving-speed / profile-velocity register [rpm].
  int max_speed_value = 1023;     ///< Largest value of that register.
  double max_speed_rpm = 59.0;    ///< No-load speed of the servo [rpm] (the simulator's limit).
};

/// One joint of the map, in the robot model's order.
struct JointMapEntry {
  std::string name;                   ///< Joint name (messages, tables), e.g. "waist".
  std::optional<ServoBinding> servo;  ///< The servo driving it (absent for line-feed maps).
  double q_min = -1e300;              ///< Lower limit of the model's joint angle [rad].
  double q_max = 1e300;               ///< Upper limit of the model's joint angle [rad].
};

/// Per-joint conversion between servo ticks and model joint angles (see the header comment).
struct JointMap {
  std::string description;            ///< Free text from the file.
  std::string source;                 ///< File it was loaded from ("" when built in code).
  std::vector<JointMapEntry> joints;  ///< One per model joint, in model order.

  /// Number of joints.
  std::size_t size() const { return joints.size(); }
  /// True when every joint has a servo (a Dynamixel source needs that).
  bool allServos() const;
  /// Model joint angle [rad] of joint `j` at servo position `tick`. Requires joints[j].servo.
  double toRadians(std::size_t j, double tick) const;
  /// Servo position (fractional) of joint `j` for model joint angle `q` [rad]. Requires a servo.
  double toTicks(std::size_t j, double q) const;
  /// Joint speed [rad/s] → servo shaft speed [rad/s] of joint `j` (times the gear ratio).
  double servoSpeed(std::size_t j, double joint_speed_rad_s) const;
  /// Sets the limits of every joint [rad] (e.g. from the robot model); sizes must match.
  /// Throws InputError naming `what` when they do not or when a lower limit exceeds its upper.
  void setLimits(const std::vector<double>& q_min, const std::vector<double>& q_max, const std::string& what);
};

/// Reads an `armcal.joint_map` v1 file. Throws InputError naming the file, joint and field.
JointMap loadJointMap(const std::filesystem::path& path);
/// Parses `armcal.joint_map` v1 YAML text; `what` names it in errors (e.g. the file name).
JointMap parseJointMap(const std::string& yaml_text, const std::string& what);
/// The map as `armcal.joint_map` v1 YAML (parseJointMap(formatJointMap(m)) == m).
std::string formatJointMap(const JointMap& map);
/// A map of `n` joints without servos, named q1…qn, unlimited (for line feeds without a file).
JointMap plainJointMap(std::size_t n);

/// Default resolution and table of a servo model for a protocol, e.g. ("AX-12A", kV1) →
/// 1024 ticks over 300°, kClassic. Throws InputError naming `what` for an unknown model or a
/// protocol the model does not speak (AX servos have no protocol 2.0).
ServoBinding servoModelDefaults(const std::string& model, DynamixelProtocol protocol, const std::string& what);

}  // namespace armcal
