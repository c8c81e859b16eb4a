#include "armcal/devices/dynamixel_joint_source.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/dynamixel_bus.hpp"
#include "armcal/devices/dynamixel_control_table.hpp"
#include "spec_query.hpp"

namespace armcal {
namespace {

using Clock = std::chrono::steady_clock;
using armcal::units::kPi;
using armcal::units::kRadPerDeg;

std::string deg(double rad) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  os << rad / kRadPerDeg << "°";
  return os.str();
}

std::string joinIds(const std::vector<int>& ids) {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : " ") + std::to_string(id);
  return out;
}

// One servo on the bus: a joint's own servo or its mirror.
struct Slot {
  std::size_t joint = 0;
  bool mirror = false;
  std::uint8_t id = 0;
  bool acks = true;  // answers writes (status return level 2)
};

// What one read of a servo's block gives.
struct Raw {
  std::int64_t tick = 0;
  bool moving = false;
  std::uint8_t error = 0;
};

class DynamixelJointSource final : public JointDriver {
 public:
  DynamixelJointSource(const DynamixelSourceOptions& options, const JointMap& map,
                       const JointSourceOptions& source_options);
  JointReading read() override;
  std::size_t jointCount() const override { return map_.size(); }
  std::string description() const override;
  void setTorque(bool on) override;
  void moveTo(const Eigen::VectorXd& q, double speed_rad_s) override;

 private:
  const ServoBinding& spec(const Slot& s) const { return *map_.joints[s.joint].servo; }
  const DynamixelControlTable& table() const { return controlTable(spec(slots_.front()).table); }
  std::string name(const Slot& s) const;
  std::string jointName(std::size_t j) const;
  void pingAll();
  [[noreturn]] void diagnoseSilence();
  void checkServos();
  void chooseReadMode();
  std::vector<Raw> readAll();
  Raw decode(const dxl::StatusPacket& st) const;
  void addFaults(const Slot& s, const Raw& raw, std::vector<std::string>& faults);
  void addJointFaults(std::size_t j, const std::vector<Raw>& raws, std::vector<std::string>& faults) const;

  DynamixelSourceOptions options_;
  JointMap map_;
  JointSourceOptions source_options_;
  DynamixelProtocol protocol_;
  std::unique_ptr<DynamixelBus> bus_;
  std::vector<Slot> slots_;
  std::vector<std::size_t> primary_;  // slot of each joint's own servo
  DynamixelReadMode mode_ = DynamixelReadMode::kSequential;
  Clock::time_point opened_;
};

DynamixelProtocol busProtocol(const DynamixelSourceOptions& options, const JointMap& map) {
  if (!map.allServos())
    throw InputError("joint map " + map.source +
                     ": a Dynamixel source needs a servo (id, zero_tick, "
                     "direction) on every joint");
  const DynamixelProtocol p = map.joints.front().servo->protocol;
  for (const auto& j : map.joints)
    if (j.servo->protocol != p)
      throw InputError("joint map " + map.source +
                       ": joints use protocol 1.0 and 2.0; one bus speaks "
                       "one protocol (give each bus its own joint source)");
  if (options.protocol && *options.protocol != p)
    throw InputError(options.port + ": the spec asks for " + protocolName(*options.protocol) + " but the joint map " +
                     map.source + " declares " + protocolName(p) + " (its 'protocol' field)");
  return p;
}

DynamixelJointSource::DynamixelJointSource(const DynamixelSourceOptions& options, const JointMap& map,
                                           const JointSourceOptions& source_options)
    : options_(options), map_(map), source_options_(source_options), protocol_(busProtocol(options, map)) {
  for (std::size_t j = 0; j < map_.size(); ++j) {
    const ServoBinding& s = *map_.joints[j].servo;
    primary_.push_back(slots_.size());
    slots_.push_back({j, false, static_cast<std::uint8_t>(s.id), true});
    if (s.mirror_id >= 0) slots_.push_back({j, true, static_cast<std::uint8_t>(s.mirror_id), true});
  }
  bus_ = std::make_unique<DynamixelBus>(SerialPort(options.port, options.baud), protocol_,
                                        DynamixelBusOptions{options.timeout_ms, options.retries});
  if (options.open_delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(options.open_delay_ms));
  bus_->port().discardInput();
  pingAll();
  checkServos();
  chooseReadMode();
  opened_ = Clock::now();
}

std::string DynamixelJointSource::jointName(std::size_t j) const {
  return "joint " + std::to_string(j + 1) + " '" + map_.joints[j].name + "'";
}

std::string DynamixelJointSource::name(const Slot& s) const {
  return "servo " + std::to_string(s.id) + " (" + jointName(s.joint) + (s.mirror ? ", mirror servo" : "") + ")";
}

void DynamixelJointSource::pingAll() {
  std::vector<int> missing, present;
  const int tries = 1 + std::max(0, options_.retries);
  for (const auto& s : slots_) {
    bool answered = false;
    for (int t = 0; t < tries && !answered; ++t) answered = bus_->answersPing(s.id);
    (answered ? present : missing).push_back(s.id);
  }
  if (missing.empty()) return;
  if (present.empty()) diagnoseSilence();
  throw DeviceError(bus_->where() + ": servo" + (missing.size() > 1 ? "s " : " ") + joinIds(missing) +
                    " did not answer a ping (servo" + (present.size() > 1 ? "s " : " ") + joinIds(present) +
                    " did); the joint map " + map_.source + " expects servos " + joinIds([&] {
                      std::vector<int> v;
                      for (auto& s : slots_) v.push_back(s.id);
                      return v;
                    }()) +
                    " — check the missing servo's id, its cable and power");
}

void DynamixelJointSource::diagnoseSilence() {
  const int id = slots_.front().id;
  const int baud = bus_->port().baud();
  std::vector<int> ids;
  for (const auto& s : slots_) ids.push_back(s.id);
  const std::string head =
      bus_->where() + ": no servo answered (expected servos " + joinIds(ids) + " of the joint map " + map_.source + ")";
  if (!options_.probe) throw DeviceError(head + " — check the baud rate, the protocol, the port and the bus power");
  const DynamixelBusOptions saved = bus_->options();
  bus_->setOptions({std::min(saved.timeout_ms, 30), 0});
  const DynamixelProtocol other = protocol_ == DynamixelProtocol::kV1 ? DynamixelProtocol::kV2 : DynamixelProtocol::kV1;
  const int rates[] = {baud, 1000000, 57600, 115200, 2000000, 3000000, 500000, 400000, 250000, 200000, 117647, 9600};
  std::string found;
  for (int rate : rates) {
    if (rate != baud && rate == rates[0]) continue;
    try {
      bus_->port().setBaud(rate);
    } catch (const Error&) {
      continue;
    }
    for (DynamixelProtocol p : {protocol_, other}) {
      if (rate == baud && p == protocol_) continue;
      bus_->setProtocol(p);
      if (bus_->answersPing(static_cast<std::uint8_t>(id))) {
        found = "servo " + std::to_string(id) + " answers at " + std::to_string(rate) + " baud with " +
                protocolName(p) + ": use baud=" + std::to_string(rate) +
                (p != protocol_ ? std::string(" and protocol ") + (p == DynamixelProtocol::kV1 ? "1" : "2") +
                                      " (in the joint map too)"
                                : "");
        break;
      }
    }
    if (!found.empty()) break;
  }
  if (!found.empty()) throw DeviceError(head + ": " + found);
  throw DeviceError(head + "; servo " + std::to_string(id) +
                    " answered at none of 9600–3000000 baud in protocol 1.0 or 2.0 — check that the port "
                    "is the servo adapter, the bus power (the servos need their own supply) and the cable");
}

void DynamixelJointSource::checkServos() {
  const DynamixelControlTable& t = table();
  for (auto& s : slots_) {
    const ServoBinding& b = spec(s);
    dxl::StatusPacket st;
    try {
      st = bus_->read(s.id, t.model_number, 2, "reading the model number of " + name(s));
    } catch (const DeviceError& e) {
      throw DeviceError(std::string(e.what()) + " (it answers pings: is its status return level 0?)");
    }
    const int number = dxl::le16(st.params.data());
    if (b.model_number != 0 && number != b.model_number)
      throw DeviceError(bus_->where() + ": " + name(s) + " reports model number " + std::to_string(number) +
                        " but the joint map " + map_.source + " says " + b.model + " (model number " +
                        std::to_string(b.model_number) + ")");
    const auto srl = bus_->read(s.id, t.status_return_level, 1, "reading the status return level of " + name(s));
    s.acks = srl.params[0] >= 2;
  }
}

void DynamixelJointSource::chooseReadMode() {
  bool all_mx = true;
  for (const auto& s : slots_) all_mx = all_mx && spec(s).model.rfind("MX", 0) == 0;
  const bool v2 = protocol_ == DynamixelProtocol::kV2;
  switch (options_.read) {
    case DynamixelReadMode::kAuto:
      mode_ = v2 ? DynamixelReadMode::kSync : (all_mx ? DynamixelReadMode::kBulk : DynamixelReadMode::kSequential);
      return;
    case DynamixelReadMode::kSync:
      if (!v2)
        throw InputError(options_.port + ": read=sync: protocol 1.0 has no sync read (use read=bulk for MX servos)");
      break;
    case DynamixelReadMode::kBulk:
      if (!v2 && !all_mx)
        throw InputError(options_.port +
                         ": read=bulk: AX servos do not answer a protocol-1.0 bulk read (MX servos "
                         "and later do); use read=sequential");
      break;
    case DynamixelReadMode::kSequential:
      break;
  }
  mode_ = options_.read;
}

std::string DynamixelJointSource::description() const {
  std::vector<int> ids;
  for (const auto& s : slots_) ids.push_back(s.id);
  const char* how = mode_ == DynamixelReadMode::kSync   ? "one sync read per reading"
                    : mode_ == DynamixelReadMode::kBulk ? "one bulk read per reading"
                                                        : "one read per servo";
  return "Dynamixel " + protocolName(protocol_) + " on " + options_.port + " at " +
         std::to_string(bus_->port().baud()) + " baud, servos " + joinIds(ids) + " (" + how + ")";
}

Raw DynamixelJointSource::decode(const dxl::StatusPacket& st) const {
  const bool x = spec(slots_.front()).table == DynamixelTable::kX;
  Raw r;
  r.error = st.error;
  if (x) {
    r.moving = st.params[0] != 0;
    r.tick = dxl::le32(st.params.data() + 10);
  } else {
    r.tick = dxl::le16(st.params.data());
    r.moving = st.params[10] != 0;
  }
  return r;
}

std::vector<Raw> DynamixelJointSource::readAll() {
  const DynamixelControlTable& t = table();
  const std::string what = "reading the present position and moving flag";
  std::vector<dxl::StatusPacket> packets;
  if (mode_ == DynamixelReadMode::kSync) {
    std::vector<std::uint8_t> ids;
    for (const auto& s : slots_) ids.push_back(s.id);
    packets = bus_->syncRead(t.block_start, t.block_length, ids, what + " (sync read)");
  } else if (mode_ == DynamixelReadMode::kBulk) {
    std::vector<dxl::BulkReadItem> items;
    for (const auto& s : slots_) items.push_back({s.id, t.block_start, t.block_length});
    packets = bus_->bulkRead(items, what + " (bulk read)");
  } else {
    for (const auto& s : slots_) packets.push_back(bus_->read(s.id, t.block_start, t.block_length, what));
  }
  std::vector<Raw> out;
  for (const auto& p : packets) out.push_back(decode(p));
  return out;
}

void DynamixelJointSource::addFaults(const Slot& s, const Raw& raw, std::vector<std::string>& faults) {
  std::vector<std::string> names;
  if (protocol_ == DynamixelProtocol::kV1) {
    names = dxl::protocol1ErrorNames(static_cast<std::uint8_t>(raw.error & ~0x50));
  } else if (raw.error & 0x80) {
    const auto st = bus_->read(s.id, table().hardware_error, 1, "reading the hardware error status of " + name(s));
    names = dxl::hardwareErrorNames(st.params[0]);
    if (names.empty()) names.push_back("alert (hardware error status 0)");
  }
  for (const auto& n : names) faults.push_back(options_.port + ": " + name(s) + ": " + n);
}

void DynamixelJointSource::addJointFaults(std::size_t j, const std::vector<Raw>& raws,
                                          std::vector<std::string>& faults) const {
  const JointMapEntry& e = map_.joints[j];
  const ServoBinding& b = *e.servo;
  const Raw& own = raws[primary_[j]];
  const double q = map_.toRadians(j, static_cast<double>(own.tick));
  const double half_tick = 0.5 * b.range_deg / b.ticks * kRadPerDeg / b.gear_ratio;
  if (q < e.q_min - half_tick || q > e.q_max + half_tick)
    faults.push_back(options_.port + ": " + jointName(j) + " (servo " + std::to_string(b.id) + "): " + deg(q) +
                     " (tick " + std::to_string(own.tick) + ") is outside the joint limits [" + deg(e.q_min) + ", " +
                     deg(e.q_max) + "]");
  // The pair is compared at rest only: while it moves, its two positions are read one after the
  // other (AX servos: one read per servo) and differ by the distance moved in between (at 150°/s
  // and ~20 ms per read, ~10 ticks), which is no slipped horn.
  if (b.mirror_id >= 0 && !own.moving && !raws[primary_[j] + 1].moving) {
    const Raw& m = raws[primary_[j] + 1];
    const double expected = b.mirror_zero_tick - (static_cast<double>(own.tick) - b.zero_tick);
    if (std::abs(static_cast<double>(m.tick) - expected) > b.mirror_tolerance_ticks)
      faults.push_back(options_.port + ": " + jointName(j) + ": mirror servo " + std::to_string(b.mirror_id) +
                       " is at tick " + std::to_string(m.tick) + ", expected " + std::to_string(std::lround(expected)) +
                       " ± " + std::to_string(std::lround(b.mirror_tolerance_ticks)) + " from servo " +
                       std::to_string(b.id) + " at " + std::to_string(own.tick) +
                       " (a slipped horn, or mirror_zero_tick is wrong)");
  }
}

JointReading DynamixelJointSource::read() {
  const auto t0 = Clock::now();
  const std::vector<Raw> raws = readAll();
  const auto t1 = Clock::now();
  JointReading r;
  r.timestamp_s = std::chrono::duration<double>(t0 - opened_ + (t1 - t0) / 2).count();
  r.q.resize(static_cast<Eigen::Index>(map_.size()));
  for (std::size_t j = 0; j < map_.size(); ++j) {
    const Raw& own = raws[primary_[j]];
    r.q[static_cast<Eigen::Index>(j)] = map_.toRadians(j, static_cast<double>(own.tick));
    r.ticks.push_back(own.tick);
    bool moving = own.moving;
    if (map_.joints[j].servo->mirror_id >= 0) moving = moving || raws[primary_[j] + 1].moving;
    r.joint_moving.push_back(moving);
    r.moving = r.moving || moving;
  }
  for (std::size_t i = 0; i < slots_.size(); ++i) addFaults(slots_[i], raws[i], r.faults);
  for (std::size_t j = 0; j < map_.size(); ++j) addJointFaults(j, raws, r.faults);
  if (!r.faults.empty() && source_options_.faults == FaultPolicy::kThrow) {
    std::string msg;
    for (const auto& f : r.faults) msg += (msg.empty() ? "" : "; ") + f;
    throw DeviceError(msg);
  }
  return r;
}

void DynamixelJointSource::setTorque(bool on) {
  for (const auto& s : slots_)
    bus_->write(s.id, table().torque_enable, {static_cast<std::uint8_t>(on ? 1 : 0)}, s.acks,
                std::string(on ? "switching torque on for " : "switching torque off for ") + name(s));
}

void DynamixelJointSource::moveTo(const Eigen::VectorXd& q, double speed_rad_s) {
  if (static_cast<std::size_t>(q.size()) != map_.size())
    throw InputError("move: " + std::to_string(q.size()) + " joint values for a joint map of " +
                     std::to_string(map_.size()) + " joints (" + map_.source + ")");
  if (!(speed_rad_s > 0) || !std::isfinite(speed_rad_s))
    throw InputError("move: the joint speed must be a positive number of rad/s");
  const DynamixelControlTable& t = table();
  struct Command {
    const Slot* slot;
    std::int64_t goal;
    std::int64_t speed;
  };
  std::vector<Command> commands;
  for (std::size_t j = 0; j < map_.size(); ++j) {
    const JointMapEntry& e = map_.joints[j];
    const ServoBinding& b = *e.servo;
    const double qj = q[static_cast<Eigen::Index>(j)];
    if (!std::isfinite(qj) || qj < e.q_min || qj > e.q_max)
      throw InputError("move: " + jointName(j) + " goal " + deg(qj) + " is outside the joint limits [" + deg(e.q_min) +
                       ", " + deg(e.q_max) + "]");
    const double tick = map_.toTicks(j, qj);
    const double rpm = map_.servoSpeed(j, speed_rad_s) * 60.0 / (2 * kPi);
    const std::int64_t speed = std::clamp<std::int64_t>(std::llround(rpm / b.speed_unit_rpm), 1, b.max_speed_value);
    const std::int64_t goal = std::llround(tick);
    const double mirror = b.mirror_zero_tick - (tick - b.zero_tick);
    for (double g : {tick, b.mirror_id >= 0 ? mirror : tick})
      if (std::llround(g) < 0 || std::llround(g) > b.ticks - 1)
        throw InputError("move: " + jointName(j) + " goal " + deg(qj) + " is tick " + std::to_string(std::llround(g)) +
                         ", outside the servo's range 0.." + std::to_string(b.ticks - 1));
    commands.push_back({&slots_[primary_[j]], goal, speed});
    if (b.mirror_id >= 0) commands.push_back({&slots_[primary_[j] + 1], std::llround(mirror), speed});
  }
  for (const auto& c : commands) {
    std::vector<std::uint8_t> data;
    auto goal = dxl::toLittleEndian(c.goal, t.position_size);
    auto speed = dxl::toLittleEndian(c.speed, t.speed_size);
    const std::uint16_t addr = t.speed_before_goal ? t.moving_speed : t.goal_position;
    if (t.speed_before_goal) {
      data = speed;
      data.insert(data.end(), goal.begin(), goal.end());
    } else {
      data = goal;
      data.insert(data.end(), speed.begin(), speed.end());
    }
    bus_->write(c.slot->id, addr, data, c.slot->acks, "writing the goal position of " + name(*c.slot));
  }
}

}  // namespace

std::unique_ptr<JointDriver> openDynamixelSource(const DynamixelSourceOptions& options, const JointMap& map,
                                                 const JointSourceOptions& source_options) {
  return std::make_unique<DynamixelJointSource>(options, map, source_options);
}

DynamixelSourceOptions parseDynamixelSpec(const std::string& rest, const std::string& spec) {
  const detail::SpecQuery q = detail::splitSpecQuery(rest, spec);
  detail::specCheckKeys(q, "baud,protocol,timeout_ms,retries,read,open_delay_ms,probe", spec);
  DynamixelSourceOptions o;
  o.port = q.target;
  if (o.port.empty())
    throw InputError("joint source '" + spec + "': expected a serial port, e.g. dynamixel:/dev/ttyUSB0?baud=1000000");
  o.baud = detail::specInt(q, "baud", 1000000, 1200, 4500000, spec);
  if (q.options.count("protocol"))
    o.protocol = detail::specInt(q, "protocol", 1, 1, 2, spec) == 1 ? DynamixelProtocol::kV1 : DynamixelProtocol::kV2;
  o.timeout_ms = detail::specInt(q, "timeout_ms", 50, 1, 10000, spec);
  o.retries = detail::specInt(q, "retries", 2, 0, 20, spec);
  o.open_delay_ms = detail::specInt(q, "open_delay_ms", 0, 0, 60000, spec);
  o.probe = detail::specInt(q, "probe", 1, 0, 1, spec) == 1;
  if (q.options.count("read")) {
    const std::string r = q.options.at("read");
    if (r == "auto")
      o.read = DynamixelReadMode::kAuto;
    else if (r == "sequential")
      o.read = DynamixelReadMode::kSequential;
    else if (r == "bulk")
      o.read = DynamixelReadMode::kBulk;
    else if (r == "sync")
      o.read = DynamixelReadMode::kSync;
    else
      throw InputError("joint source '" + spec + "': option 'read': expected auto, sequential, bulk or sync, got '" +
                       r + "'");
  }
  return o;
}

}  // namespace armcal
