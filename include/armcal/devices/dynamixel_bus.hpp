// armcal/devices/dynamixel_bus.hpp — transactions with Dynamixel servos on one serial port.
//
// A DynamixelBus owns a SerialPort and speaks one protocol (1.0 or 2.0) on it. Each transaction
// sends an instruction packet and waits for the status packet(s) it asks for, with a timeout per
// packet (`timeout_ms`, plus the packet's own transmit time) and `retries` repetitions after a
// timeout or a corrupt answer. Failures are DeviceErrors that name the port, the protocol and baud
// rate, the servo id, what was being done and what was expected, and say what usually causes it:
//
//   /dev/ttyUSB0 (protocol 1.0, 1000000 baud): servo 3 did not answer (reading the present
//   position; 3 tries, 50 ms each): expected a status packet from servo 3 — check its id, the
//   baud rate, the protocol and the bus power
//
// Status error bits are returned to the caller (StatusPacket::error), except those that mean the
// servo did not execute the instruction (protocol 1.0 instruction/checksum errors, any protocol-2.0
// error number), which make the transaction fail after its retries.
//
//   armcal::DynamixelBus bus(armcal::SerialPort("/dev/ttyUSB0", 1000000), armcal::DynamixelProtocol::kV1);
//   auto st = bus.read(1, 36, 2, "reading the present position");   // st.params = {lo, hi}
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "armcal/devices/dynamixel_protocol.hpp"
#include "armcal/devices/serial_port.hpp"

namespace armcal {

/// Timing of bus transactions.
struct DynamixelBusOptions {
  int timeout_ms = 50;  ///< Wait for each status packet after the instruction went out [ms].
  int retries = 2;      ///< Extra tries after a timeout or a corrupt status packet.
};

/// Transactions on one Dynamixel bus (see the header comment).
class DynamixelBus {
 public:
  DynamixelBus(SerialPort port, DynamixelProtocol protocol, DynamixelBusOptions options = {});

  /// The protocol spoken.
  DynamixelProtocol protocol() const { return protocol_; }
  /// Switches the protocol (probing).
  void setProtocol(DynamixelProtocol protocol) { protocol_ = protocol; }
  /// The port (e.g. to change its baud rate while probing).
  SerialPort& port() { return port_; }
  /// "/dev/ttyUSB0 (protocol 1.0, 1000000 baud)" — the prefix of every message.
  std::string where() const;
  /// Options in use.
  const DynamixelBusOptions& options() const { return options_; }
  /// Sets the options (e.g. a single short try while probing).
  void setOptions(const DynamixelBusOptions& options) { options_ = options; }

  /// PING; throws DeviceError when the servo does not answer.
  dxl::StatusPacket ping(std::uint8_t id);
  /// PING with one try; false when nothing (valid) came back.
  bool answersPing(std::uint8_t id);
  /// READ of `length` bytes at `address`; `what` says what is read ("the present position").
  dxl::StatusPacket read(std::uint8_t id, std::uint16_t address, std::uint16_t length, const std::string& what);
  /// WRITE of `data` at `address`; waits for the status packet when `expect_status`.
  void write(std::uint8_t id, std::uint16_t address, const std::vector<std::uint8_t>& data, bool expect_status,
             const std::string& what);
  /// SYNC READ (protocol 2.0): one status packet per id, in `ids` order. Throws DeviceError naming
  /// the first id that did not answer.
  std::vector<dxl::StatusPacket> syncRead(std::uint16_t address, std::uint16_t length,
                                          const std::vector<std::uint8_t>& ids, const std::string& what);
  /// BULK READ (protocol 1.0 on MX servos, or 2.0): one status packet per item, in order.
  std::vector<dxl::StatusPacket> bulkRead(const std::vector<dxl::BulkReadItem>& items, const std::string& what);

  /// Status packets with a bad checksum/CRC seen so far (each was retried).
  std::size_t checksumErrors() const { return checksum_errors_; }
  /// Transactions that timed out at least once.
  std::size_t timeouts() const { return timeouts_; }

 private:
  enum class Outcome { kOk, kTimeout, kGarbage, kBadCheck, kWrongId, kRefused };
  struct Attempt {
    Outcome outcome = Outcome::kTimeout;
    std::vector<dxl::StatusPacket> packets;  // in order of `ids`
    std::string detail;                      // e.g. the checksum values, the refused error
    std::size_t failed_index = 0;            // which expected answer failed
  };
  Attempt exchange(const std::vector<std::uint8_t>& packet, const std::vector<std::uint8_t>& ids, int tries);
  Attempt receive(const std::vector<std::uint8_t>& ids, std::size_t request_bytes);
  std::vector<dxl::StatusPacket> transact(const std::vector<std::uint8_t>& packet, const std::vector<std::uint8_t>& ids,
                                          const std::string& what);
  [[noreturn]] void fail(const Attempt& a, const std::vector<std::uint8_t>& ids, const std::string& what,
                         int tries) const;

  SerialPort port_;
  DynamixelProtocol protocol_;
  DynamixelBusOptions options_;
  std::size_t checksum_errors_ = 0;
  std::size_t timeouts_ = 0;
};

/// "protocol 1.0" / "protocol 2.0".
std::string protocolName(DynamixelProtocol protocol);

}  // namespace armcal
