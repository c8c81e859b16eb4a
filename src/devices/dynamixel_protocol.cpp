#include "armcal/devices/dynamixel_protocol.hpp"

#include <array>
#include <stdexcept>

namespace armcal::dxl {
namespace {

constexpr std::size_t kMaxPayload2 = 1024;  // longer "packets" are noise: resynchronise

constexpr std::array<std::uint16_t, 256> makeCrcTable() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    std::uint16_t crc = static_cast<std::uint16_t>(i << 8);
    for (int b = 0; b < 8; ++b) crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x8005 : crc << 1);
    table[i] = crc;
  }
  return table;
}
constexpr auto kCrcTable = makeCrcTable();

// Inserts a 0xFD after every FF FF FD inside body (the instruction … parameter bytes).
std::vector<std::uint8_t> stuff(const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> out;
  out.reserve(body.size() + 4);
  for (std::uint8_t b : body) {
    out.push_back(b);
    const std::size_t n = out.size();
    if (n >= 3 && out[n - 3] == 0xFF && out[n - 2] == 0xFF && out[n - 1] == 0xFD) out.push_back(0xFD);
  }
  return out;
}

// Removes the stuffing bytes again.
std::vector<std::uint8_t> unstuff(const std::uint8_t* p, std::size_t n) {
  std::vector<std::uint8_t> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t m = out.size();
    if (p[i] == 0xFD && m >= 3 && out[m - 3] == 0xFF && out[m - 2] == 0xFF && out[m - 1] == 0xFD) continue;
    out.push_back(p[i]);
  }
  return out;
}

std::vector<std::uint8_t> frame1(std::uint8_t id, std::uint8_t first, const std::vector<std::uint8_t>& params) {
  if (params.size() > 253) throw std::invalid_argument("protocol 1.0 packet longer than 255 bytes");
  std::vector<std::uint8_t> p;
  p.reserve(params.size() + 6);
  for (std::uint8_t b :
       {std::uint8_t{0xFF}, std::uint8_t{0xFF}, id, static_cast<std::uint8_t>(params.size() + 2), first})
    p.push_back(b);
  for (std::uint8_t b : params) p.push_back(b);
  p.push_back(checksum1(p.data() + 2, p.size() - 2));
  return p;
}

std::vector<std::uint8_t> frame2(std::uint8_t id, std::vector<std::uint8_t> body) {
  body = stuff(body);
  const std::size_t len = body.size() + 2;
  std::vector<std::uint8_t> p;
  p.reserve(body.size() + 9);
  for (std::uint8_t b : {std::uint8_t{0xFF}, std::uint8_t{0xFF}, std::uint8_t{0xFD}, std::uint8_t{0x00}, id,
                         static_cast<std::uint8_t>(len & 0xFF), static_cast<std::uint8_t>(len >> 8)})
    p.push_back(b);
  for (std::uint8_t b : body) p.push_back(b);
  const std::uint16_t crc = crc16(p.data(), p.size());
  p.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  p.push_back(static_cast<std::uint8_t>(crc >> 8));
  return p;
}

void put16(std::vector<std::uint8_t>& v, std::uint16_t x) {
  v.push_back(static_cast<std::uint8_t>(x & 0xFF));
  v.push_back(static_cast<std::uint8_t>(x >> 8));
}

}  // namespace

std::uint8_t checksum1(const std::uint8_t* data, std::size_t n) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += data[i];
  return static_cast<std::uint8_t>(~sum & 0xFF);
}

std::uint16_t crc16(const std::uint8_t* data, std::size_t n) {
  std::uint16_t crc = 0;
  for (std::size_t i = 0; i < n; ++i)
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ data[i]) & 0xFF]);
  return crc;
}

std::vector<std::uint8_t> toLittleEndian(std::int64_t value, int size) {
  std::vector<std::uint8_t> out;
  const auto u = static_cast<std::uint64_t>(value);
  for (int i = 0; i < size; ++i) out.push_back(static_cast<std::uint8_t>((u >> (8 * i)) & 0xFF));
  return out;
}

std::vector<std::uint8_t> encodeInstruction(DynamixelProtocol protocol, std::uint8_t id, std::uint8_t instruction,
                                            const std::vector<std::uint8_t>& params) {
  if (protocol == DynamixelProtocol::kV1) return frame1(id, instruction, params);
  std::vector<std::uint8_t> body = {instruction};
  body.insert(body.end(), params.begin(), params.end());
  return frame2(id, std::move(body));
}

std::vector<std::uint8_t> encodeStatus(DynamixelProtocol protocol, const StatusPacket& status) {
  if (protocol == DynamixelProtocol::kV1) return frame1(status.id, status.error, status.params);
  std::vector<std::uint8_t> body = {kStatus, status.error};
  body.insert(body.end(), status.params.begin(), status.params.end());
  return frame2(status.id, std::move(body));
}

std::optional<StatusPacket> toStatus(DynamixelProtocol protocol, const Packet& packet) {
  StatusPacket s;
  s.id = packet.id;
  if (protocol == DynamixelProtocol::kV1) {
    s.error = packet.instruction;
    s.params = packet.payload;
    return s;
  }
  if (packet.instruction != kStatus || packet.payload.empty()) return std::nullopt;
  s.error = packet.payload[0];
  s.params.assign(packet.payload.begin() + 1, packet.payload.end());
  return s;
}

std::vector<std::uint8_t> pingPacket(DynamixelProtocol protocol, std::uint8_t id) {
  return encodeInstruction(protocol, id, kPing, {});
}

std::vector<std::uint8_t> readPacket(DynamixelProtocol protocol, std::uint8_t id, std::uint16_t address,
                                     std::uint16_t length) {
  std::vector<std::uint8_t> params;
  if (protocol == DynamixelProtocol::kV1) {
    params = {static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(length)};
  } else {
    put16(params, address);
    put16(params, length);
  }
  return encodeInstruction(protocol, id, kRead, params);
}

std::vector<std::uint8_t> writePacket(DynamixelProtocol protocol, std::uint8_t id, std::uint16_t address,
                                      const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> params;
  if (protocol == DynamixelProtocol::kV1)
    params.push_back(static_cast<std::uint8_t>(address));
  else
    put16(params, address);
  params.insert(params.end(), data.begin(), data.end());
  return encodeInstruction(protocol, id, kWrite, params);
}

std::vector<std::uint8_t> syncReadPacket(std::uint16_t address, std::uint16_t length,
                                         const std::vector<std::uint8_t>& ids) {
  std::vector<std::uint8_t> params;
  put16(params, address);
  put16(params, length);
  params.insert(params.end(), ids.begin(), ids.end());
  return encodeInstruction(DynamixelProtocol::kV2, kBroadcastId, kSyncRead, params);
}

std::vector<std::uint8_t> syncWritePacket(DynamixelProtocol protocol, std::uint16_t address, std::uint16_t length,
                                          const std::vector<SyncWriteItem>& items) {
  std::vector<std::uint8_t> params;
  if (protocol == DynamixelProtocol::kV1) {
    params = {static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(length)};
  } else {
    put16(params, address);
    put16(params, length);
  }
  for (const auto& item : items) {
    if (item.data.size() != length) throw std::invalid_argument("sync write item of the wrong length");
    params.push_back(item.id);
    params.insert(params.end(), item.data.begin(), item.data.end());
  }
  return encodeInstruction(protocol, kBroadcastId, kSyncWrite, params);
}

std::vector<std::uint8_t> bulkReadPacket(DynamixelProtocol protocol, const std::vector<BulkReadItem>& items) {
  std::vector<std::uint8_t> params;
  if (protocol == DynamixelProtocol::kV1) {
    params.push_back(0x00);
    for (const auto& item : items) {
      params.push_back(static_cast<std::uint8_t>(item.length));
      params.push_back(item.id);
      params.push_back(static_cast<std::uint8_t>(item.address));
    }
  } else {
    for (const auto& item : items) {
      params.push_back(item.id);
      put16(params, item.address);
      put16(params, item.length);
    }
  }
  return encodeInstruction(protocol, kBroadcastId, kBulkRead, params);
}

void PacketParser::feed(const std::uint8_t* data, std::size_t n) { buffer_.insert(buffer_.end(), data, data + n); }

void PacketParser::skip(std::size_t n) {
  skipped_ += n;
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n));
}

std::optional<Packet> PacketParser::next() { return protocol_ == DynamixelProtocol::kV1 ? next1() : next2(); }

std::optional<Packet> PacketParser::next1() {
  for (;;) {
    // Find FF FF followed by an id that is not FF (FF FF FF … is a header with extra FF).
    std::size_t i = 0;
    while (i + 2 < buffer_.size() && !(buffer_[i] == 0xFF && buffer_[i + 1] == 0xFF && buffer_[i + 2] != 0xFF)) ++i;
    skip(i);
    if (buffer_.size() < 4) return std::nullopt;
    const std::size_t len = buffer_[3];
    if (len < 2) {  // impossible length: not a header
      skip(1);
      continue;
    }
    const std::size_t total = 4 + len;
    if (buffer_.size() < total) return std::nullopt;
    Packet p;
    p.id = buffer_[2];
    p.instruction = buffer_[4];
    p.payload.assign(buffer_.begin() + 5, buffer_.begin() + static_cast<std::ptrdiff_t>(total - 1));
    p.check_received = buffer_[total - 1];
    p.check_expected = checksum1(buffer_.data() + 2, total - 3);
    p.check_ok = p.check_received == p.check_expected;
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(total));
    return p;
  }
}

std::optional<Packet> PacketParser::next2() {
  for (;;) {
    std::size_t i = 0;
    while (i + 3 < buffer_.size() &&
           !(buffer_[i] == 0xFF && buffer_[i + 1] == 0xFF && buffer_[i + 2] == 0xFD && buffer_[i + 3] == 0x00))
      ++i;
    skip(i);
    if (buffer_.size() < 7) return std::nullopt;
    const std::size_t len = le16(buffer_.data() + 5);
    if (len < 3 || len > kMaxPayload2 || buffer_[4] == 0xFF || buffer_[4] == 0xFD) {
      skip(1);
      continue;
    }
    const std::size_t total = 7 + len;
    if (buffer_.size() < total) return std::nullopt;
    Packet p;
    p.id = buffer_[4];
    const std::vector<std::uint8_t> body = unstuff(buffer_.data() + 7, len - 2);
    p.instruction = body.empty() ? 0 : body[0];
    if (!body.empty()) p.payload.assign(body.begin() + 1, body.end());
    p.check_received = le16(buffer_.data() + total - 2);
    p.check_expected = crc16(buffer_.data(), total - 2);
    p.check_ok = p.check_received == p.check_expected;
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(total));
    return p;
  }
}

std::vector<std::string> protocol1ErrorNames(std::uint8_t error) {
  static const char* const kNames[8] = {"input voltage error",
                                        "angle limit error",
                                        "overheating error",
                                        "range error",
                                        "checksum error (the servo received a corrupt packet)",
                                        "overload error",
                                        "instruction error",
                                        "bit 7 (undefined)"};
  std::vector<std::string> out;
  for (int b = 0; b < 8; ++b)
    if (error & (1u << b)) out.emplace_back(kNames[b]);
  return out;
}

std::string protocol2ErrorName(std::uint8_t error) {
  switch (error & 0x7F) {
    case 0:
      return "";
    case 1:
      return "result fail";
    case 2:
      return "instruction error";
    case 3:
      return "CRC error (the servo received a corrupt packet)";
    case 4:
      return "data range error";
    case 5:
      return "data length error";
    case 6:
      return "data limit error";
    case 7:
      return "access error";
    default:
      return "error number " + std::to_string(error & 0x7F);
  }
}

std::vector<std::string> hardwareErrorNames(std::uint8_t status) {
  static const char* const kNames[8] = {"input voltage error",
                                        "bit 1",
                                        "overheating error",
                                        "motor encoder error",
                                        "electrical shock error",
                                        "overload error",
                                        "bit 6",
                                        "bit 7"};
  std::vector<std::string> out;
  for (int b = 0; b < 8; ++b)
    if (status & (1u << b)) out.emplace_back(kNames[b]);
  return out;
}

}  // namespace armcal::dxl
