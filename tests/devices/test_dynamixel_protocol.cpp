// Dynamixel packets against the ROBOTIS e-manual's own example packets ("Protocol 1.0" and
// "Protocol 2.0" pages, docs/en/dxl/protocol1.md and protocol2.md of ROBOTIS-GIT/emanual), byte
// for byte, then round trips through the parser, byte stuffing, resynchronisation and corruption.
#include <gtest/gtest.h>

#include <vector>

#include "armcal/devices/dynamixel_protocol.hpp"

namespace {

using armcal::DynamixelProtocol;
namespace dxl = armcal::dxl;
using Bytes = std::vector<std::uint8_t>;
constexpr auto P1 = DynamixelProtocol::kV1;
constexpr auto P2 = DynamixelProtocol::kV2;

Bytes status(DynamixelProtocol p, std::uint8_t id, std::uint8_t error, Bytes params) {
  dxl::StatusPacket s;
  s.id = id;
  s.error = error;
  s.params = std::move(params);
  return dxl::encodeStatus(p, s);
}

std::vector<dxl::Packet> parseAll(DynamixelProtocol p, const Bytes& bytes) {
  dxl::PacketParser parser(p);
  parser.feed(bytes.data(), bytes.size());
  std::vector<dxl::Packet> out;
  while (auto pk = parser.next()) out.push_back(*pk);
  return out;
}

TEST(DynamixelProtocol1, ManualChecksumExample) {
  // "Instruction Packet should be 0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDC."
  EXPECT_EQ(dxl::encodeInstruction(P1, 0x01, 0x03, {0x0C, 0x64, 0xAA}),
            (Bytes{0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDC}));
}

TEST(DynamixelProtocol1, ManualPingAndReadExamples) {
  EXPECT_EQ(dxl::pingPacket(P1, 1), (Bytes{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}));
  EXPECT_EQ(status(P1, 1, 0, {}), (Bytes{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC}));
  // Read Present Temperature (43 = 0x2B), 1 byte; the answer is 0x20 (32 °C).
  EXPECT_EQ(dxl::readPacket(P1, 1, 0x2B, 1), (Bytes{0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC}));
  EXPECT_EQ(status(P1, 1, 0, {0x20}), (Bytes{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB}));
  // Broadcast write of ID (3) = 1.
  EXPECT_EQ(dxl::writePacket(P1, 0xFE, 3, {0x01}), (Bytes{0xFF, 0xFF, 0xFE, 0x04, 0x03, 0x03, 0x01, 0xF6}));
  // Factory reset of ID 0 and its answer.
  EXPECT_EQ(dxl::encodeInstruction(P1, 0x00, dxl::kFactoryReset, {}), (Bytes{0xFF, 0xFF, 0x00, 0x02, 0x06, 0xF7}));
  EXPECT_EQ(status(P1, 0, 0, {}), (Bytes{0xFF, 0xFF, 0x00, 0x02, 0x00, 0xFD}));
}

TEST(DynamixelProtocol1, ManualSyncWriteAndBulkReadExamples) {
  // ID 0: goal 0x010, speed 0x150; ID 1: goal 0x220, speed 0x360 (addresses 30, 32).
  EXPECT_EQ(dxl::syncWritePacket(P1, 0x1E, 4, {{0, {0x10, 0x00, 0x50, 0x01}}, {1, {0x20, 0x02, 0x60, 0x03}}}),
            (Bytes{0xFF, 0xFF, 0xFE, 0x0E, 0x83, 0x1E, 0x04, 0x00, 0x10, 0x00, 0x50, 0x01, 0x01, 0x20, 0x02, 0x60, 0x03,
                   0x67}));
  EXPECT_EQ(dxl::bulkReadPacket(P1, {{1, 0x1E, 2}, {2, 0x24, 2}}),
            (Bytes{0xFF, 0xFF, 0xFE, 0x09, 0x92, 0x00, 0x02, 0x01, 0x1E, 0x02, 0x02, 0x24, 0x1D}));
  EXPECT_EQ(status(P1, 1, 0, {0x00, 0x80}), (Bytes{0xFF, 0xFF, 0x01, 0x04, 0x00, 0x00, 0x80, 0x7A}));
  EXPECT_EQ(status(P1, 2, 0, {0x00, 0x80}), (Bytes{0xFF, 0xFF, 0x02, 0x04, 0x00, 0x00, 0x80, 0x79}));
}

TEST(DynamixelProtocol1, ManualErrorExampleOverloadAndOverheating) {
  // "0xFF 0xFF 0x01 0x02 0x24 0xD8 ... Overload and Overheating Errors have occurred."
  const auto packets = parseAll(P1, {0xFF, 0xFF, 0x01, 0x02, 0x24, 0xD8});
  ASSERT_EQ(packets.size(), 1u);
  ASSERT_TRUE(packets[0].check_ok);
  const auto st = dxl::toStatus(P1, packets[0]);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->error, 0x24);
  EXPECT_EQ(dxl::protocol1ErrorNames(st->error), (std::vector<std::string>{"overheating error", "overload error"}));
}

TEST(DynamixelProtocol2, ManualCrcExamples) {
  EXPECT_EQ(dxl::pingPacket(P2, 1), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
  EXPECT_EQ(dxl::pingPacket(P2, 0xFE), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x03, 0x00, 0x01, 0x31, 0x42}));
  // Ping answers: model 1030 (0x0406), firmware 38.
  EXPECT_EQ(status(P2, 1, 0, {0x06, 0x04, 0x26}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D}));
  EXPECT_EQ(status(P2, 2, 0, {0x06, 0x04, 0x26}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x6F, 0x6D}));
  // Read Present Position (132, 4 bytes) = 166.
  EXPECT_EQ(dxl::readPacket(P2, 1, 132, 4),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15}));
  EXPECT_EQ(status(P2, 1, 0, {0xA6, 0x00, 0x00, 0x00}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0}));
  // Write Goal Position (116) = 512, and its status.
  EXPECT_EQ(dxl::writePacket(P2, 1, 116, dxl::toLittleEndian(512, 4)),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00, 0x00, 0xCA, 0x89}));
  EXPECT_EQ(status(P2, 1, 0, {}), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C}));
  EXPECT_EQ(dxl::encodeInstruction(P2, 1, dxl::kReboot, {}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x08, 0x2F, 0x4E}));
}

TEST(DynamixelProtocol2, ManualSyncAndBulkExamples) {
  EXPECT_EQ(dxl::syncReadPacket(132, 4, {1, 2}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00, 0x01, 0x02, 0xCE, 0xFA}));
  EXPECT_EQ(status(P2, 2, 0, {0x1F, 0x08, 0x00, 0x00}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x08, 0x00, 0x00, 0xBA, 0xBE}));
  EXPECT_EQ(dxl::syncWritePacket(P2, 116, 4, {{1, dxl::toLittleEndian(150, 4)}, {2, dxl::toLittleEndian(170, 4)}}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00,
                   0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87}));
  EXPECT_EQ(dxl::bulkReadPacket(P2, {{1, 144, 2}, {2, 146, 1}}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0D, 0x00, 0x92, 0x01, 0x90,
                   0x00, 0x02, 0x00, 0x02, 0x92, 0x00, 0x01, 0x00, 0x1A, 0x05}));
  EXPECT_EQ(status(P2, 1, 0, {0x77, 0x00}),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x06, 0x00, 0x55, 0x00, 0x77, 0x00, 0xC3, 0x69}));
  EXPECT_EQ(status(P2, 2, 0, {0x24}), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x05, 0x00, 0x55, 0x00, 0x24, 0x8B, 0xA9}));
}

TEST(DynamixelProtocol2, ByteStuffingRoundTrip) {
  const Bytes data = {0xFF, 0xFF, 0xFD, 0x11, 0xFF, 0xFF, 0xFD};
  const Bytes pkt = dxl::writePacket(P2, 3, 0x0200, data);
  // Each FF FF FD inside instruction…parameters gains a stuffing FD, counted in LEN.
  const Bytes body(pkt.begin() + 7, pkt.end() - 2);
  EXPECT_EQ(body, (Bytes{0x03, 0x00, 0x02, 0xFF, 0xFF, 0xFD, 0xFD, 0x11, 0xFF, 0xFF, 0xFD, 0xFD}));
  EXPECT_EQ(dxl::le16(pkt.data() + 5), body.size() + 2);
  const auto packets = parseAll(P2, pkt);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_TRUE(packets[0].check_ok);
  EXPECT_EQ(packets[0].instruction, dxl::kWrite);
  Bytes expect = {0x00, 0x02};
  expect.insert(expect.end(), data.begin(), data.end());
  EXPECT_EQ(packets[0].payload, expect);
}

TEST(DynamixelProtocol, RoundTripsAndResynchronisation) {
  for (auto p : {P1, P2}) {
    const Bytes a = status(p, 7, 0x20, {1, 2, 3, 0xFF});
    const Bytes b = status(p, 9, 0, {0x55});
    Bytes stream = {0x00, 0xFF, 0x13, 0xFF};  // noise before
    stream.insert(stream.end(), a.begin(), a.end());
    stream.insert(stream.end(), b.begin(), b.end());
    // Fed one byte at a time: packets come out whole, noise is skipped and counted.
    dxl::PacketParser parser(p);
    std::vector<dxl::StatusPacket> got;
    for (std::uint8_t byte : stream) {
      parser.feed(&byte, 1);
      while (auto pk = parser.next()) {
        ASSERT_TRUE(pk->check_ok);
        got.push_back(*dxl::toStatus(p, *pk));
      }
    }
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].id, 7);
    EXPECT_EQ(got[0].error, 0x20);
    EXPECT_EQ(got[0].params, (Bytes{1, 2, 3, 0xFF}));
    EXPECT_EQ(got[1].id, 9);
    EXPECT_EQ(got[1].params, (Bytes{0x55}));
    EXPECT_GE(parser.skippedBytes(), 3u);
  }
}

TEST(DynamixelProtocol, CorruptChecksumIsReportedNotDropped) {
  for (auto p : {P1, P2}) {
    Bytes a = status(p, 4, 0, {0x10, 0x02});
    a.back() ^= 0x5A;
    const auto packets = parseAll(p, a);
    ASSERT_EQ(packets.size(), 1u);
    EXPECT_FALSE(packets[0].check_ok);
    EXPECT_NE(packets[0].check_received, packets[0].check_expected);
    EXPECT_EQ(packets[0].id, 4);
  }
}

TEST(DynamixelProtocol, ErrorNames) {
  EXPECT_EQ(dxl::protocol2ErrorName(0x83), "CRC error (the servo received a corrupt packet)");
  EXPECT_EQ(dxl::protocol2ErrorName(0x80), "");
  EXPECT_EQ(dxl::hardwareErrorNames(0x25),
            (std::vector<std::string>{"input voltage error", "overheating error", "overload error"}));
  EXPECT_EQ(dxl::protocol1ErrorNames(0x01), (std::vector<std::string>{"input voltage error"}));
}

}  // namespace
