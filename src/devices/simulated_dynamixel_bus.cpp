#include "armcal/devices/simulated_dynamixel_bus.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "armcal/core/error.hpp"
#include "armcal/devices/dynamixel_control_table.hpp"
#include "armcal/devices/dynamixel_protocol.hpp"
#include "armcal/devices/serial_port.hpp"

namespace armcal {
namespace {

using Clock = std::chrono::steady_clock;

// Model numbers the simulated servos report (those the client does not check are plausible
// values from the e-manual tables; the client checks only numbers listed in servoModelDefaults).
int reportedModelNumber(const ServoBinding& s) {
  if (s.model_number != 0) return s.model_number;
  if (s.model == "AX-18A") return 18;
  if (s.model == "AX-12W") return 300;
  return s.table == DynamixelTable::kX ? 1020 : 12;
}

struct Servo {
  int id = 1;
  ServoBinding spec;
  std::vector<std::uint8_t> image;  // control table
  double pos = 0;                   // present position [ticks]
  Clock::time_point last = Clock::now();
  bool missing = false;
  int corrupt = 0;  // status packets still to corrupt (−1: all)
  std::uint8_t error_bits = 0;

  const DynamixelControlTable& table() const { return controlTable(spec.table); }
  std::int64_t get(std::uint16_t addr, int size) const {
    std::uint32_t v = 0;
    for (int i = 0; i < size; ++i) v |= static_cast<std::uint32_t>(image[addr + i]) << (8 * i);
    return size == 4 ? static_cast<std::int32_t>(v) : static_cast<std::int64_t>(v);
  }
  void set(std::uint16_t addr, std::int64_t value, int size) {
    const auto bytes = dxl::toLittleEndian(value, size);
    std::copy(bytes.begin(), bytes.end(), image.begin() + addr);
  }
  bool torqueOn() const { return image[table().torque_enable] != 0; }
  double goal() const { return static_cast<double>(get(table().goal_position, table().position_size)); }
  bool moving() const { return torqueOn() && std::abs(goal() - pos) > 1e-9; }
  bool bulkCapable(DynamixelProtocol p) const { return p == DynamixelProtocol::kV2 || spec.model.rfind("MX", 0) == 0; }
};

void initImage(Servo& s) {
  const auto& t = s.table();
  const bool x = s.spec.table == DynamixelTable::kX;
  s.image.assign(x ? 700 : 256, 0);
  s.set(t.model_number, reportedModelNumber(s.spec), 2);
  s.image[x ? 6 : 2] = 40;  // firmware version
  s.image[x ? 7 : 3] = static_cast<std::uint8_t>(s.id);
  s.image[x ? 8 : 4] = 1;    // baud rate code (1 Mbps; informative only)
  s.image[x ? 9 : 5] = 250;  // return delay time
  s.image[t.status_return_level] = 2;
  if (x) {
    s.image[11] = 3;  // position control mode
    s.image[13] = 2;
    s.set(48, s.spec.ticks - 1, 4);  // max position limit
    s.set(144, 120, 2);              // 12.0 V
    s.image[146] = 40;               // 40 °C
  } else {
    s.set(8, s.spec.ticks - 1, 2);  // CCW angle limit
    s.image[11] = 70;
    s.image[12] = 60;
    s.image[13] = 140;
    s.set(14, 1023, 2);
    s.image[17] = 36;
    s.image[18] = 36;
    s.set(34, 1023, 2);
    s.image[42] = 120;
    s.image[43] = 40;
    s.set(48, 32, 2);
  }
  s.set(t.goal_position, static_cast<std::int64_t>(std::lround(s.pos)), t.position_size);
}

}  // namespace

struct SimulatedDynamixelBus::Impl {
  SimulatedBusOptions options;
  std::vector<Servo> servos;
  std::map<int, std::size_t> index;
  int master = -1;
  int slave = -1;
  int wake[2] = {-1, -1};
  std::string slave_path;
  std::thread thread;
  mutable std::mutex mutex;
  bool silent = false;
  std::map<std::uint8_t, std::size_t> counts;
  std::map<std::pair<std::uint8_t, int>, std::size_t> counts_by_id;
  std::size_t packets = 0;

  Servo& servo(int id) {
    auto it = index.find(id);
    if (it == index.end()) throw InputError("simulated bus: no servo with id " + std::to_string(id));
    return servos[it->second];
  }
  const Servo& servo(int id) const { return const_cast<Impl*>(this)->servo(id); }

  // Advances servo `s` to `now` (motion at the moving speed towards the goal).
  void update(Servo& s, Clock::time_point now) const {
    const double dt = std::chrono::duration<double>(now - s.last).count();
    s.last = now;
    if (!s.torqueOn() || dt <= 0) return;
    const auto& t = s.table();
    const double value = static_cast<double>(s.get(t.moving_speed, t.speed_size));
    double rpm = value <= 0 ? s.spec.max_speed_rpm : std::min(value * s.spec.speed_unit_rpm, s.spec.max_speed_rpm);
    rpm *= options.speed_scale;
    const double ticks_per_s = rpm / 60.0 * s.spec.ticks * 360.0 / s.spec.range_deg;
    const double d = s.goal() - s.pos;
    const double step = ticks_per_s * dt;
    s.pos = std::abs(d) <= step ? s.goal() : s.pos + (d > 0 ? step : -step);
  }

  std::vector<std::uint8_t> statusBytes(Servo& s, std::uint8_t op_error, const std::vector<std::uint8_t>& params) {
    dxl::StatusPacket st;
    st.id = static_cast<std::uint8_t>(s.id);
    st.params = params;
    if (options.protocol == DynamixelProtocol::kV1) {
      st.error = static_cast<std::uint8_t>(op_error | s.error_bits);
    } else {
      st.error = static_cast<std::uint8_t>(op_error | (s.error_bits ? 0x80 : 0));
    }
    auto bytes = dxl::encodeStatus(options.protocol, st);
    if (s.corrupt != 0) {
      bytes.back() ^= 0x5A;
      if (s.corrupt > 0) --s.corrupt;
    }
    return bytes;
  }

  std::vector<std::uint8_t> readBlock(Servo& s, std::size_t addr, std::size_t len, bool& range_error) {
    const auto& t = s.table();
    update(s, Clock::now());
    s.set(t.present_position, static_cast<std::int64_t>(std::lround(s.pos)), t.position_size);
    s.image[t.moving] = s.moving() ? 1 : 0;
    if (t.hardware_error) s.image[t.hardware_error] = s.error_bits;
    range_error = addr + len > s.image.size();
    if (range_error) return {};
    return std::vector<std::uint8_t>(s.image.begin() + static_cast<std::ptrdiff_t>(addr),
                                     s.image.begin() + static_cast<std::ptrdiff_t>(addr + len));
  }

  // Applies a write; returns the operation error to report (protocol-specific code).
  std::uint8_t applyWrite(Servo& s, std::size_t addr, const std::uint8_t* data, std::size_t len) {
    const bool v1 = options.protocol == DynamixelProtocol::kV1;
    if (addr + len > s.image.size()) return v1 ? 0x08 : 0x07;
    update(s, Clock::now());
    const bool was_on = s.torqueOn();
    std::vector<std::uint8_t> old = s.image;
    std::copy(data, data + len, s.image.begin() + static_cast<std::ptrdiff_t>(addr));
    const double g = s.goal();
    if (g < 0 || g > s.spec.ticks - 1) {
      s.image = old;
      return v1 ? 0x08 : 0x06;  // range error / data limit error
    }
    if (!was_on && s.torqueOn()) s.last = Clock::now();
    return 0;
  }

  std::vector<std::uint8_t> handle(const dxl::Packet& p) {
    ++packets;
    ++counts[p.instruction];
    ++counts_by_id[{p.instruction, p.id}];
    if (silent || ttyBaud(slave) != options.baud) return {};
    const bool v1 = options.protocol == DynamixelProtocol::kV1;
    if (p.id == dxl::kBroadcastId) return handleBroadcast(p);
    auto it = index.find(p.id);
    if (it == index.end()) return {};
    Servo& s = servos[it->second];
    if (s.missing) return {};
    const auto& t = s.table();
    const std::uint8_t srl = s.image[t.status_return_level];
    const std::size_t a = v1 ? 1 : 2;  // address bytes
    switch (p.instruction) {
      case dxl::kPing: {
        std::vector<std::uint8_t> params;
        if (!v1) params = {s.image[0], s.image[1], s.image[6]};
        return statusBytes(s, 0, params);
      }
      case dxl::kRead: {
        if (srl < 1) return {};  // status return level 0: answers pings only
        if (p.payload.size() != 2 * a) return statusBytes(s, v1 ? 0x40 : 0x05, {});
        const std::size_t addr = v1 ? p.payload[0] : dxl::le16(p.payload.data());
        const std::size_t len = v1 ? p.payload[1] : dxl::le16(p.payload.data() + 2);
        bool range = false;
        auto data = readBlock(s, addr, len, range);
        return statusBytes(s, range ? (v1 ? 0x08 : 0x07) : 0, data);
      }
      case dxl::kWrite: {
        if (p.payload.size() < a + 1) return statusBytes(s, v1 ? 0x40 : 0x05, {});
        const std::size_t addr = v1 ? p.payload[0] : dxl::le16(p.payload.data());
        const std::uint8_t err = applyWrite(s, addr, p.payload.data() + a, p.payload.size() - a);
        if (s.image[t.status_return_level] < 2 && srl < 2) return {};
        return statusBytes(s, err, {});
      }
      default:
        return statusBytes(s, v1 ? 0x40 : 0x02, {});
    }
  }

  std::vector<std::uint8_t> handleBroadcast(const dxl::Packet& p) {
    const bool v1 = options.protocol == DynamixelProtocol::kV1;
    std::vector<std::uint8_t> out;
    auto append = [&](const std::vector<std::uint8_t>& b) { out.insert(out.end(), b.begin(), b.end()); };
    auto answering = [&](int id) -> Servo* {
      auto it = index.find(id);
      if (it == index.end() || servos[it->second].missing) return nullptr;
      return &servos[it->second];
    };
    if (p.instruction == dxl::kSyncWrite) {
      const std::size_t a = v1 ? 1 : 2;
      if (p.payload.size() < 2 * a) return {};
      const std::size_t addr = v1 ? p.payload[0] : dxl::le16(p.payload.data());
      const std::size_t len = v1 ? p.payload[1] : dxl::le16(p.payload.data() + 2);
      for (std::size_t i = 2 * a; i + 1 + len <= p.payload.size(); i += 1 + len)
        if (Servo* s = answering(p.payload[i])) applyWrite(*s, addr, p.payload.data() + i + 1, len);
      return {};
    }
    if (!v1 && p.instruction == dxl::kSyncRead && p.payload.size() >= 4) {
      const std::size_t addr = dxl::le16(p.payload.data());
      const std::size_t len = dxl::le16(p.payload.data() + 2);
      // Each servo answers after the one before it: a missing servo silences the rest.
      for (std::size_t i = 4; i < p.payload.size(); ++i) {
        Servo* s = answering(p.payload[i]);
        if (!s) break;
        bool range = false;
        auto data = readBlock(*s, addr, len, range);
        append(statusBytes(*s, range ? 0x07 : 0, data));
      }
      return out;
    }
    if (p.instruction == dxl::kBulkRead) {
      const std::size_t start = v1 ? 1 : 0, step = v1 ? 3 : 5;
      for (std::size_t i = start; i + step <= p.payload.size(); i += step) {
        const int id = v1 ? p.payload[i + 1] : p.payload[i];
        const std::size_t addr = v1 ? p.payload[i + 2] : dxl::le16(p.payload.data() + i + 1);
        const std::size_t len = v1 ? p.payload[i] : dxl::le16(p.payload.data() + i + 3);
        Servo* s = answering(id);
        if (!s || !s->bulkCapable(options.protocol)) break;  // AX servos ignore bulk read
        bool range = false;
        auto data = readBlock(*s, addr, len, range);
        append(statusBytes(*s, range ? (v1 ? 0x08 : 0x07) : 0, data));
      }
      return out;
    }
    if (!v1 && p.instruction == dxl::kPing) {
      for (auto& s : servos)
        if (!s.missing) append(statusBytes(s, 0, {s.image[0], s.image[1], s.image[6]}));
    }
    return out;
  }

  void writeAll(const std::vector<std::uint8_t>& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t k = ::write(master, bytes.data() + done, bytes.size() - done);
      if (k > 0) {
        done += static_cast<std::size_t>(k);
      } else if (k < 0 && (errno == EAGAIN || errno == EINTR)) {
        pollfd pf{master, POLLOUT, 0};
        if (::poll(&pf, 1, 200) <= 0) return;  // the client stopped reading: drop the answer
      } else {
        return;
      }
    }
  }

  void run() {
    dxl::PacketParser parser(options.protocol);
    std::uint8_t buf[512];
    for (;;) {
      pollfd fds[2] = {{master, POLLIN, 0}, {wake[0], POLLIN, 0}};
      if (::poll(fds, 2, 100) < 0 && errno != EINTR) return;
      if (fds[1].revents) return;
      if (!(fds[0].revents & POLLIN)) continue;
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n <= 0) continue;
      parser.feed(buf, static_cast<std::size_t>(n));
      while (auto p = parser.next()) {
        if (!p->check_ok) continue;  // a servo ignores a corrupt instruction packet
        std::vector<std::uint8_t> answer;
        {
          std::lock_guard<std::mutex> lock(mutex);
          answer = handle(*p);
        }
        if (!answer.empty()) writeAll(answer);
      }
    }
  }
};

SimulatedDynamixelBus::SimulatedDynamixelBus(std::vector<SimulatedServo> servos, SimulatedBusOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.options = options;
  for (const auto& sv : servos) {
    const std::string what = "simulated servo " + std::to_string(sv.id);
    if (sv.id < 0 || sv.id > 252) throw InputError(what + ": id outside 0..252");
    if (d.index.count(sv.id)) throw InputError(what + ": id used twice");
    Servo s;
    s.id = sv.id;
    s.spec = servoModelDefaults(sv.model, options.protocol, what);
    s.pos = std::clamp(sv.position, 0.0, static_cast<double>(s.spec.ticks - 1));
    initImage(s);
    d.index[s.id] = d.servos.size();
    d.servos.push_back(std::move(s));
  }
  char name[256] = {0};
  if (::openpty(&d.master, &d.slave, name, nullptr, nullptr) != 0)
    throw DeviceError(std::string("simulated Dynamixel bus: openpty failed: ") + std::strerror(errno));
  d.slave_path = name;
  termios tio{};
  ::tcgetattr(d.slave, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(d.slave, TCSANOW, &tio);
  setTtyBaud(d.slave, options.baud);
  ::fcntl(d.master, F_SETFL, ::fcntl(d.master, F_GETFL) | O_NONBLOCK);
  ::fcntl(d.master, F_SETFD, FD_CLOEXEC);
  ::fcntl(d.slave, F_SETFD, FD_CLOEXEC);
  if (::pipe2(d.wake, O_CLOEXEC) != 0) {
    ::close(d.master);
    ::close(d.slave);
    throw DeviceError(std::string("simulated Dynamixel bus: pipe failed: ") + std::strerror(errno));
  }
  d.thread = std::thread([&d] { d.run(); });
}

SimulatedDynamixelBus::~SimulatedDynamixelBus() {
  Impl& d = *impl_;
  const char c = 'q';
  (void)!::write(d.wake[1], &c, 1);
  if (d.thread.joinable()) d.thread.join();
  for (int fd : {d.master, d.slave, d.wake[0], d.wake[1]})
    if (fd >= 0) ::close(fd);
}

const std::string& SimulatedDynamixelBus::slavePath() const { return impl_->slave_path; }

std::vector<int> SimulatedDynamixelBus::ids() const {
  std::vector<int> out;
  for (const auto& s : impl_->servos) out.push_back(s.id);
  return out;
}

double SimulatedDynamixelBus::position(int id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Servo& s = impl_->servo(id);
  impl_->update(s, Clock::now());
  return s.pos;
}

std::vector<double> SimulatedDynamixelBus::positions() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<double> out;
  const auto now = Clock::now();
  for (auto& s : impl_->servos) {
    impl_->update(s, now);
    out.push_back(s.pos);
  }
  return out;
}

int SimulatedDynamixelBus::goal(int id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return static_cast<int>(impl_->servo(id).goal());
}

bool SimulatedDynamixelBus::torque(int id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->servo(id).torqueOn();
}

bool SimulatedDynamixelBus::moving(int id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Servo& s = impl_->servo(id);
  impl_->update(s, Clock::now());
  return s.moving();
}

void SimulatedDynamixelBus::setPosition(int id, double tick) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Servo& s = impl_->servo(id);
  impl_->update(s, Clock::now());
  s.pos = std::clamp(tick, 0.0, static_cast<double>(s.spec.ticks - 1));
  if (s.torqueOn())
    s.set(s.table().goal_position, static_cast<std::int64_t>(std::lround(s.pos)), s.table().position_size);
}

void SimulatedDynamixelBus::setSilent(bool silent) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->silent = silent;
}

void SimulatedDynamixelBus::setMissing(int id, bool missing) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->servo(id).missing = missing;
}

void SimulatedDynamixelBus::corruptChecksums(int id, int count) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->servo(id).corrupt = count;
}

void SimulatedDynamixelBus::setErrorBits(int id, std::uint8_t bits) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->servo(id).error_bits = bits;
}

void SimulatedDynamixelBus::setBaud(int baud) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->options.baud = baud;
}

void SimulatedDynamixelBus::setStatusReturnLevel(int id, int level) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Servo& s = impl_->servo(id);
  s.image[s.table().status_return_level] = static_cast<std::uint8_t>(std::clamp(level, 0, 2));
}

std::size_t SimulatedDynamixelBus::instructionCount(std::uint8_t instruction) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->counts.find(instruction);
  return it == impl_->counts.end() ? 0 : it->second;
}

std::size_t SimulatedDynamixelBus::instructionCount(std::uint8_t instruction, int id) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->counts_by_id.find({instruction, id});
  return it == impl_->counts_by_id.end() ? 0 : it->second;
}

std::size_t SimulatedDynamixelBus::packetsReceived() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->packets;
}

std::vector<SimulatedServo> simulatedServos(const JointMap& map, const Eigen::VectorXd& q) {
  if (static_cast<std::size_t>(q.size()) != map.size())
    throw InputError("simulated servos: " + std::to_string(q.size()) + " joint angles for a joint map of " +
                     std::to_string(map.size()) + " joints");
  std::vector<SimulatedServo> out;
  for (std::size_t j = 0; j < map.size(); ++j) {
    const auto& b = map.joints[j].servo;
    if (!b) throw InputError("simulated servos: joint " + std::to_string(j + 1) + " of the joint map has no servo");
    const double tick = map.toTicks(j, q[static_cast<Eigen::Index>(j)]);
    const double mirror = b->mirror_zero_tick - (tick - b->zero_tick);
    for (double t : {tick, b->mirror_id >= 0 ? mirror : tick})
      if (t < 0 || t > b->ticks - 1)
        throw InputError("simulated servos: joint " + std::to_string(j + 1) + " at tick " + std::to_string(t) +
                         " is outside the servo's range 0.." + std::to_string(b->ticks - 1));
    out.push_back({b->id, b->model, tick});
    if (b->mirror_id >= 0) out.push_back({b->mirror_id, b->model, mirror});
  }
  return out;
}

Eigen::VectorXd simulatedJointAngles(const SimulatedDynamixelBus& bus, const JointMap& map) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(map.size()));
  for (std::size_t j = 0; j < map.size(); ++j) {
    const auto& b = map.joints[j].servo;
    if (!b)
      throw InputError("simulated joint angles: joint " + std::to_string(j + 1) + " of the joint map has no servo");
    q[static_cast<Eigen::Index>(j)] = map.toRadians(j, bus.position(b->id));
  }
  return q;
}

}  // namespace armcal
