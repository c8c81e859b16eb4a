#include "armcal/devices/dynamixel_bus.hpp"

#include <sstream>
#include <utility>

#include "armcal/core/error.hpp"

namespace armcal {
namespace {

std::string hex(std::uint32_t v, int digits) {
  std::ostringstream os;
  os << "0x" << std::hex << std::uppercase;
  os.width(digits);
  os.fill('0');
  os << v;
  return os.str();
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::string protocolName(DynamixelProtocol protocol) {
  return protocol == DynamixelProtocol::kV1 ? "protocol 1.0" : "protocol 2.0";
}

DynamixelBus::DynamixelBus(SerialPort port, DynamixelProtocol protocol, DynamixelBusOptions options)
    : port_(std::move(port)), protocol_(protocol), options_(options) {}

std::string DynamixelBus::where() const {
  return port_.path() + " (" + protocolName(protocol_) + ", " + std::to_string(port_.baud()) + " baud)";
}

DynamixelBus::Attempt DynamixelBus::receive(const std::vector<std::uint8_t>& ids, std::size_t request_bytes) {
  Attempt a;
  a.outcome = Outcome::kOk;
  dxl::PacketParser parser(protocol_);
  const auto slack = std::chrono::milliseconds(options_.timeout_ms) + port_.transmitTime(64);
  auto deadline = SerialPort::Clock::now() + port_.transmitTime(request_bytes) + slack;
  std::uint8_t buf[512];
  std::size_t received = 0;
  while (a.packets.size() < ids.size()) {
    if (auto p = parser.next()) {
      const std::uint8_t want = ids[a.packets.size()];
      a.failed_index = a.packets.size();
      if (!p->check_ok) {
        a.outcome = Outcome::kBadCheck;
        a.detail = "received " + hex(p->check_received, protocol_ == DynamixelProtocol::kV1 ? 2 : 4) + ", computed " +
                   hex(p->check_expected, protocol_ == DynamixelProtocol::kV1 ? 2 : 4);
        return a;
      }
      auto status = dxl::toStatus(protocol_, *p);
      if (!status) continue;  // protocol 2.0: an echoed instruction packet, not a status
      if (status->id != want) {
        bool duplicate = false;  // a late answer of a servo already heard (after a retry)
        for (const auto& got : a.packets) duplicate = duplicate || got.id == status->id;
        if (duplicate) continue;
        a.outcome = Outcome::kWrongId;
        a.detail = std::to_string(status->id);
        return a;
      }
      const bool v1 = protocol_ == DynamixelProtocol::kV1;
      const std::uint8_t refused = v1 ? (status->error & 0x50) : (status->error & 0x7F);
      if (refused) {
        a.outcome = Outcome::kRefused;
        a.detail = v1 ? joinNames(dxl::protocol1ErrorNames(refused)) : dxl::protocol2ErrorName(refused);
        return a;
      }
      a.packets.push_back(std::move(*status));
      deadline = SerialPort::Clock::now() + slack;
      continue;
    }
    const std::size_t n = port_.readSome(buf, sizeof buf, deadline);
    if (n == 0) {
      a.failed_index = a.packets.size();
      a.outcome = (received > 0 && parser.skippedBytes() > 0) || (received > 0 && a.packets.empty())
                      ? Outcome::kGarbage
                      : Outcome::kTimeout;
      a.detail = std::to_string(received);
      return a;
    }
    received += n;
    parser.feed(buf, n);
  }
  return a;
}

DynamixelBus::Attempt DynamixelBus::exchange(const std::vector<std::uint8_t>& packet,
                                             const std::vector<std::uint8_t>& ids, int tries) {
  Attempt a;
  for (int t = 0; t < tries; ++t) {
    port_.discardInput();
    port_.write(packet.data(), packet.size());
    a = receive(ids, packet.size());
    if (a.outcome == Outcome::kOk) return a;
    if (a.outcome == Outcome::kBadCheck) ++checksum_errors_;
    if (a.outcome == Outcome::kTimeout) ++timeouts_;
  }
  return a;
}

void DynamixelBus::fail(const Attempt& a, const std::vector<std::uint8_t>& ids, const std::string& what,
                        int tries) const {
  const std::string id = std::to_string(ids.at(a.failed_index));
  const std::string tried = std::to_string(tries) + (tries == 1 ? " try" : " tries") + ", " +
                            std::to_string(options_.timeout_ms) + " ms each";
  switch (a.outcome) {
    case Outcome::kTimeout:
      throw DeviceError(where() + ": servo " + id + " did not answer (" + what + "; " + tried +
                        "): expected a status packet from servo " + id +
                        " — check its id, the baud rate, the protocol and the bus power");
    case Outcome::kGarbage:
      throw DeviceError(where() + ": servo " + id + ": received " + a.detail + " bytes that are not a " +
                        protocolName(protocol_) + " status packet (" + what + "; " + tried +
                        "): wrong baud rate or protocol, or noise on the bus");
    case Outcome::kBadCheck:
      throw DeviceError(where() + ": servo " + id + ": status packet with a bad " +
                        (protocol_ == DynamixelProtocol::kV1 ? "checksum" : "CRC") + " (" + a.detail +
                        ") on every one of " + std::to_string(tries) + " tries (" + what +
                        "): noise on the bus, a loose cable, or two servos sharing id " + id);
    case Outcome::kWrongId:
      throw DeviceError(where() + ": expected an answer from servo " + id + ", got one from servo " + a.detail + " (" +
                        what + "): two servos share an id, or a late answer");
    case Outcome::kRefused:
      throw DeviceError(where() + ": servo " + id + " did not execute the instruction (" + what + "): it reported " +
                        a.detail);
    case Outcome::kOk:
      break;
  }
  throw DeviceError(where() + ": servo " + id + ": " + what + " failed");
}

std::vector<dxl::StatusPacket> DynamixelBus::transact(const std::vector<std::uint8_t>& packet,
                                                      const std::vector<std::uint8_t>& ids, const std::string& what) {
  const int tries = 1 + std::max(0, options_.retries);
  Attempt a = exchange(packet, ids, tries);
  if (a.outcome != Outcome::kOk) fail(a, ids, what, tries);
  return std::move(a.packets);
}

dxl::StatusPacket DynamixelBus::ping(std::uint8_t id) {
  return transact(dxl::pingPacket(protocol_, id), {id}, "ping").front();
}

bool DynamixelBus::answersPing(std::uint8_t id) {
  return exchange(dxl::pingPacket(protocol_, id), {id}, 1).outcome == Outcome::kOk;
}

dxl::StatusPacket DynamixelBus::read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                                     const std::string& what) {
  auto st = transact(dxl::readPacket(protocol_, id, address, length), {id}, what).front();
  if (st.params.size() != length)
    throw DeviceError(where() + ": servo " + std::to_string(id) + " answered " + std::to_string(st.params.size()) +
                      " bytes instead of " + std::to_string(length) + " (" + what + ")");
  return st;
}

void DynamixelBus::write(std::uint8_t id, std::uint16_t address, const std::vector<std::uint8_t>& data,
                         bool expect_status, const std::string& what) {
  const auto packet = dxl::writePacket(protocol_, id, address, data);
  if (expect_status) {
    transact(packet, {id}, what);
    return;
  }
  port_.write(packet.data(), packet.size());
}

std::vector<dxl::StatusPacket> DynamixelBus::syncRead(std::uint16_t address, std::uint16_t length,
                                                      const std::vector<std::uint8_t>& ids, const std::string& what) {
  if (protocol_ != DynamixelProtocol::kV2) throw InputError(where() + ": sync read exists in protocol 2.0 only");
  auto out = transact(dxl::syncReadPacket(address, length, ids), ids, what);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].params.size() != length)
      throw DeviceError(where() + ": servo " + std::to_string(ids[i]) + " answered " +
                        std::to_string(out[i].params.size()) + " bytes instead of " + std::to_string(length) + " (" +
                        what + ")");
  return out;
}

std::vector<dxl::StatusPacket> DynamixelBus::bulkRead(const std::vector<dxl::BulkReadItem>& items,
                                                      const std::string& what) {
  std::vector<std::uint8_t> ids;
  for (const auto& it : items) ids.push_back(it.id);
  auto out = transact(dxl::bulkReadPacket(protocol_, items), ids, what);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].params.size() != items[i].length)
      throw DeviceError(where() + ": servo " + std::to_string(ids[i]) + " answered " +
                        std::to_string(out[i].params.size()) + " bytes instead of " + std::to_string(items[i].length) +
                        " (" + what + ")");
  return out;
}

}  // namespace armcal
