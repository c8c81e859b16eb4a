// armcal/devices/dynamixel_protocol.hpp — Dynamixel protocol 1.0 and 2.0 packets, bytes only.
//
// Both protocols frame a packet as a header, the target id, a length, an instruction (or, in a
// protocol-1 status packet, the error byte), parameters and a check:
//
//   protocol 1.0:  FF FF  ID  LEN  INST|ERR  P1 … PN  CHK          LEN = N + 2
//                  CHK = ~(ID + LEN + INST + P1 + … + PN) & 0xFF
//   protocol 2.0:  FF FF FD 00  ID  LEN_L LEN_H  INST  [ERR]  P1 … PN  CRC_L CRC_H
//                  LEN = N + 3 (+1 for ERR in status packets, whose INST is 0x55);
//                  CRC-16 (polynomial 0x8005, initial 0, no reflection) over every byte before it;
//                  inside INST…PN every FF FF FD is followed by a stuffing FD (counted in LEN).
//
// (ROBOTIS e-manual, "Protocol 1.0" and "Protocol 2.0"; tests/devices check the encoder against
// the manual's example packets byte for byte.) This header builds instruction and status packets
// and parses a byte stream back into packets with PacketParser, which resynchronises on noise and
// reports a bad checksum/CRC instead of silently dropping the packet. It knows nothing about ports,
// servos or control tables (dynamixel_bus.hpp, dynamixel_control_table.hpp).
//
//   auto bytes = armcal::dxl::readPacket(armcal::DynamixelProtocol::kV1, 1, 36, 2);
//   // FF FF 01 04 02 24 02 D2
//   armcal::dxl::PacketParser parser(armcal::DynamixelProtocol::kV1);
//   parser.feed(rx, n);
//   while (auto p = parser.next()) { if (p->check_ok) use(p->id, p->payload); }
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "armcal/devices/joint_map.hpp"

namespace armcal::dxl {

/// Instruction codes (protocol 1.0 uses the same values for those it has).
enum Instruction : std::uint8_t {
  kPing = 0x01,
  kRead = 0x02,
  kWrite = 0x03,
  kRegWrite = 0x04,
  kAction = 0x05,
  kFactoryReset = 0x06,
  kReboot = 0x08,
  kStatus = 0x55,    ///< Protocol 2.0 status packets.
  kSyncRead = 0x82,  ///< Protocol 2.0 only.
  kSyncWrite = 0x83,
  kBulkRead = 0x92,   ///< Protocol 1.0: MX and later only (AX servos do not answer it).
  kBulkWrite = 0x93,  ///< Protocol 2.0 only.
};

/// Broadcast id: every servo executes the packet; only ping and the sync/bulk reads answer.
constexpr std::uint8_t kBroadcastId = 0xFE;

/// `~(sum of bytes) & 0xFF` — the protocol-1.0 checksum of `n` bytes (ID … last parameter).
std::uint8_t checksum1(const std::uint8_t* data, std::size_t n);
/// The protocol-2.0 CRC-16 (poly 0x8005, init 0) of `n` bytes.
std::uint16_t crc16(const std::uint8_t* data, std::size_t n);

/// A packet of either kind. For instruction packets `instruction` is the instruction and `payload`
/// its parameters. For status packets `instruction` is the error byte in protocol 1.0 and 0x55 in
/// protocol 2.0, where the error byte is then payload[0]; StatusPacket hides that difference.
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;
  std::vector<std::uint8_t> payload;
  bool check_ok = true;              ///< False when the checksum/CRC did not match.
  std::uint32_t check_received = 0;  ///< Checksum/CRC found in the packet.
  std::uint32_t check_expected = 0;  ///< Checksum/CRC computed over the received bytes.
};

/// A status packet, protocol-independent.
struct StatusPacket {
  std::uint8_t id = 0;
  std::uint8_t error = 0;  ///< P1: error bits; P2: alert bit 0x80 | error number.
  std::vector<std::uint8_t> params;
};

/// Encodes an instruction packet (protocol 2.0 with byte stuffing).
std::vector<std::uint8_t> encodeInstruction(DynamixelProtocol protocol, std::uint8_t id, std::uint8_t instruction,
                                            const std::vector<std::uint8_t>& params);
/// Encodes a status packet (what a servo sends; used by the simulated bus).
std::vector<std::uint8_t> encodeStatus(DynamixelProtocol protocol, const StatusPacket& status);
/// Converts a parsed packet to a StatusPacket; nullopt when it is not a status packet (protocol
/// 2.0: instruction ≠ 0x55 or no error byte).
std::optional<StatusPacket> toStatus(DynamixelProtocol protocol, const Packet& packet);

/// PING instruction.
std::vector<std::uint8_t> pingPacket(DynamixelProtocol protocol, std::uint8_t id);
/// READ of `length` bytes from `address`.
std::vector<std::uint8_t> readPacket(DynamixelProtocol protocol, std::uint8_t id, std::uint16_t address,
                                     std::uint16_t length);
/// WRITE of `data` at `address`.
std::vector<std::uint8_t> writePacket(DynamixelProtocol protocol, std::uint8_t id, std::uint16_t address,
                                      const std::vector<std::uint8_t>& data);
/// SYNC READ (protocol 2.0 only): the same `length` bytes at `address` from every id, in order.
std::vector<std::uint8_t> syncReadPacket(std::uint16_t address, std::uint16_t length,
                                         const std::vector<std::uint8_t>& ids);
/// One device's part of a SYNC WRITE.
struct SyncWriteItem {
  std::uint8_t id = 0;
  std::vector<std::uint8_t> data;  ///< Exactly `length` bytes.
};
/// SYNC WRITE of `length` bytes at `address` to several ids (no status packet).
std::vector<std::uint8_t> syncWritePacket(DynamixelProtocol protocol, std::uint16_t address, std::uint16_t length,
                                          const std::vector<SyncWriteItem>& items);
/// One device's part of a BULK READ.
struct BulkReadItem {
  std::uint8_t id = 0;
  std::uint16_t address = 0;
  std::uint16_t length = 0;
};
/// BULK READ (protocol 1.0 on MX servos, and protocol 2.0): answers come in the items' order.
std::vector<std::uint8_t> bulkReadPacket(DynamixelProtocol protocol, const std::vector<BulkReadItem>& items);

/// Splits a received byte stream into packets (see the header comment).
class PacketParser {
 public:
  explicit PacketParser(DynamixelProtocol protocol) : protocol_(protocol) {}
  /// Appends received bytes.
  void feed(const std::uint8_t* data, std::size_t n);
  /// The next complete packet (check_ok false when corrupt), or nullopt until more bytes come.
  std::optional<Packet> next();
  /// Bytes skipped while looking for a header (noise, garbage at a wrong baud rate).
  std::size_t skippedBytes() const { return skipped_; }
  /// Drops everything buffered.
  void clear() { buffer_.clear(); }

 private:
  std::optional<Packet> next1();
  std::optional<Packet> next2();
  void skip(std::size_t n);  // drops n bytes that are not (the start of) a packet
  DynamixelProtocol protocol_;
  std::vector<std::uint8_t> buffer_;
  std::size_t skipped_ = 0;
};

/// Names of the protocol-1.0 error bits set in `error`, e.g. {"overload", "overheating"}.
std::vector<std::string> protocol1ErrorNames(std::uint8_t error);
/// Name of the protocol-2.0 error number in `error & 0x7F` ("" for 0), e.g. "CRC error".
std::string protocol2ErrorName(std::uint8_t error);
/// Names of the bits set in an X-series Hardware Error Status byte (address 70).
std::vector<std::string> hardwareErrorNames(std::uint8_t status);

/// Little-endian helpers.
inline std::uint16_t le16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
inline std::int32_t le32(const std::uint8_t* p) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                                   (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24));
}
/// `value` as `size` (1, 2 or 4) little-endian bytes.
std::vector<std::uint8_t> toLittleEndian(std::int64_t value, int size);

}  // namespace armcal::dxl
