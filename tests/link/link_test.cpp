// The robot link's two protocols against docs/ROBOT_LINK.md: the bytes written out here by hand
// from the document (and the Create 2 OI's specification), not taken from the code's output.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "link/protocol/create2_oi.h"
#include "link/protocol/udp_protocol.h"

namespace pushbench::link {
namespace {

TEST(UdpProtocol, CommandsAreTheDocumentsLines) {
  Command vel{Command::Kind::kVelocity, 17, 0.05, -0.3};
  EXPECT_EQ(format(vel), "PB1 VEL 17 0.050000 -0.300000\n");
  EXPECT_EQ(format(Command{Command::Kind::kStop, 18, 0, 0}), "PB1 STOP 18\n");
  EXPECT_EQ(format(Command{Command::Kind::kHeartbeat, 19, 0, 0}), "PB1 HB 19\n");
  const Command back = parse_command("PB1 VEL 17 0.05 -0.3");  // the newline is optional
  EXPECT_EQ(back.kind, Command::Kind::kVelocity);
  EXPECT_EQ(back.seq, 17u);
  EXPECT_DOUBLE_EQ(back.v, 0.05);
  EXPECT_DOUBLE_EQ(back.omega, -0.3);
  EXPECT_EQ(parse_command("PB1 STOP 4294967295\n").seq, 4294967295u);
  EXPECT_EQ(parse_command("PB1 HB 3").kind, Command::Kind::kHeartbeat);
}

TEST(UdpProtocol, AcksCarryOdometryBumpsAndTheDeadman) {
  Ack a;
  a.seq = 17, a.t_ms = 5120, a.left = 0.0125, a.right = -0.013, a.bumps = 2, a.stopped = true;
  EXPECT_EQ(format(a), "PB1 ACK 17 5120 0.012500 -0.013000 2 1\n");
  const Ack b = parse_ack("PB1 ACK 17 5120 0.0125 -0.013 2 1\n");
  EXPECT_EQ(b.seq, 17u);
  EXPECT_EQ(b.t_ms, 5120u);
  EXPECT_DOUBLE_EQ(b.left, 0.0125);
  EXPECT_DOUBLE_EQ(b.right, -0.013);
  EXPECT_EQ(b.bumps, 2);
  EXPECT_TRUE(b.stopped);
}

/// The message of the ProtocolError that parsing `d` throws ("" if it does not throw).
template <typename Parse>
std::string error_of(Parse parse, const std::string& d) {
  try {
    parse(d);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

TEST(UdpProtocol, BadDatagramsNameTheFieldAndTheText) {
  const auto cmd = [](const std::string& d) { parse_command(d); };
  const auto ack = [](const std::string& d) { parse_ack(d); };
  const std::pair<std::string, std::string> cases[] = {
      {"", "an empty datagram"},
      {"\n", "an empty datagram"},
      {"PB2 VEL 1 0 0", "does not start with PB1"},
      {"PB1", "no message type"},
      {"PB1 FLY 1", "unknown type 'FLY' (VEL, STOP or HB)"},
      {"PB1 VEL 1 0.1", "VEL: 4 fields, 5 expected"},
      {"PB1 VEL 1 0.1 0 7", "VEL: 6 fields, 5 expected"},
      {"PB1  VEL 1 0 0", "an empty field"},
      {"PB1 VEL 0 0 0", "seq: 0 (sequence numbers start at 1)"},
      {"PB1 VEL -3 0 0", "seq: '-3' is not an unsigned integer"},
      {"PB1 VEL 4294967296 0 0", "seq: '4294967296' is not an unsigned integer"},
      {"PB1 VEL 5 nan 0", "VEL v (m/s): 'nan' is not a finite number"},
      {"PB1 VEL 5 0.1x 0", "VEL v (m/s): '0.1x' is not a finite number"},
      {"PB1 VEL 5 1.5 0", "VEL v (m/s): '1.5' is beyond +-1"},
      {"PB1 VEL 5 0 -11", "VEL omega (rad/s): '-11' is beyond +-10"},
      {"PB1 STOP", "STOP: 2 fields, 3 expected"},
      {std::string("PB1 VEL 5 0\0 0", 13), "not one printable line"},
      {"PB1 VEL 5 0 0\r\n", "not one printable line"},
      {"PB1 HB " + std::string(200, '1'), "datagram of 207 bytes (at most 128)"},
  };
  for (const auto& [d, why] : cases) {
    const std::string e = error_of(cmd, d);
    EXPECT_NE(e.find(why), std::string::npos) << "'" << d << "' gave '" << e << "'";
  }
  EXPECT_NE(error_of(ack, "PB1 VEL 1 0 0").find("'VEL' is not ACK"), std::string::npos);
  EXPECT_NE(error_of(ack, "PB1 ACK 1 5 0 0 16 0").find("bumps: '16' has bits above 3"),
            std::string::npos);
  EXPECT_NE(error_of(ack, "PB1 ACK 1 5 0 0 0 2").find("stopped: '2' is not 0 or 1"),
            std::string::npos);
  EXPECT_NE(error_of(ack, "PB1 ACK 1 5 0 0 0").find("ACK: 7 fields, 8 expected"),
            std::string::npos);
}

TEST(Create2, CommandsAreTheOpenInterfacesBytes) {
  EXPECT_EQ(oi::start(), std::vector<uint8_t>{128});
  EXPECT_EQ(oi::safe(), std::vector<uint8_t>{131});
  // Drive Direct: right then left, signed 16 bits high byte first: -200 = 0xFF38, 500 = 0x01F4.
  EXPECT_EQ(oi::drive_direct(-200, 500), (std::vector<uint8_t>{145, 0xFF, 0x38, 0x01, 0xF4}));
  EXPECT_THROW(oi::drive_direct(501, 0), std::invalid_argument);
  EXPECT_THROW(oi::drive_direct(0, -501), std::invalid_argument);
  EXPECT_EQ(oi::stream_sensors(), (std::vector<uint8_t>{148, 7, 7, 9, 10, 11, 12, 43, 44}));
}

TEST(Create2, WheelSpeedsKeepTheCurvatureWhenScaledDown) {
  const auto ws = [](double v, double w) {
    const oi::WheelSpeeds s = oi::wheel_speeds(v, w);
    return std::pair<int, int>{s.right, s.left};
  };
  EXPECT_EQ(ws(0.05, 0.0), (std::pair<int, int>{50, 50}));
  // Turning on the spot at 1 rad/s: each wheel at 0.235 / 2 m/s = 117.5 mm/s, rounded away.
  EXPECT_EQ(ws(0.0, 1.0), (std::pair<int, int>{118, -118}));
  EXPECT_EQ(ws(0.6, 0.0), (std::pair<int, int>{500, 500}));
  // 635 and 165 mm/s, scaled by 500 / 635: 500 and 129.9.
  EXPECT_EQ(ws(0.4, 2.0), (std::pair<int, int>{500, 130}));
  EXPECT_EQ(ws(std::nan(""), 0.0), (std::pair<int, int>{0, 0}));
}

// One stream frame: bumps right and left (3), the front-left cliff, left encoder 0x1234, right
// 0xFFFE. The bytes sum to 754 = 2 x 256 + 242 before the checksum, so the checksum is 14.
const std::vector<uint8_t> kFrame{19, 16, 7,  3,    9,    0,  10,   1,    11, 0,
                                  12, 0,  43, 0x12, 0x34, 44, 0xFF, 0xFE, 14};

void expect_the_frame(const oi::Sensors& s) {
  EXPECT_TRUE(s.bump_right);
  EXPECT_TRUE(s.bump_left);
  EXPECT_FALSE(s.drop_right);
  EXPECT_FALSE(s.drop_left);
  EXPECT_EQ(s.cliff, (std::array<bool, 4>{false, true, false, false}));
  EXPECT_EQ(s.left_count, 0x1234);
  EXPECT_EQ(s.right_count, 0xFFFE);
}

TEST(Create2, TheStreamIsReadByteByByte) {
  oi::StreamParser p;
  for (size_t i = 0; i + 1 < kFrame.size(); ++i)
    EXPECT_TRUE(p.feed(&kFrame[i], 1).empty()) << "a frame before byte " << i;
  const auto got = p.feed(&kFrame.back(), 1);
  ASSERT_EQ(got.size(), 1u);
  expect_the_frame(got[0]);
  EXPECT_EQ(p.bad_frames(), 0);
}

TEST(Create2, NoiseAndDamagedFramesAreSkippedAndReadingResynchronises) {
  oi::StreamParser p;
  std::vector<uint8_t> bytes{0x00, 19, 5, 0x42};  // noise, with a header byte in it
  std::vector<uint8_t> damaged = kFrame;
  damaged[13] ^= 0x01;  // one bit of the left encoder: the checksum no longer holds
  bytes.insert(bytes.end(), damaged.begin(), damaged.end());
  bytes.insert(bytes.end(), kFrame.begin(), kFrame.end());
  std::vector<uint8_t> drop = kFrame;
  drop[2] = 8;  // a packet the stream did not ask for (with its checksum made right)
  drop.back() = static_cast<uint8_t>(drop.back() + 1);
  bytes.insert(bytes.end(), drop.begin(), drop.end());
  bytes.insert(bytes.end(), kFrame.begin(), kFrame.end());
  const auto got = p.feed(bytes.data(), bytes.size());
  ASSERT_EQ(got.size(), 2u);
  expect_the_frame(got[0]);
  expect_the_frame(got[1]);
  EXPECT_GE(p.bad_frames(), 3);  // the noise's header, the damaged frame, the foreign packet
}

TEST(Create2, EncoderCountsWrap) {
  EXPECT_EQ(oi::count_delta(65530, 4), 10);
  EXPECT_EQ(oi::count_delta(4, 65530), -10);
  EXPECT_EQ(oi::count_delta(100, 100), 0);
  // 508.8 counts a turn of a 72 mm wheel: 0.4446 mm a count.
  EXPECT_NEAR(oi::kMetresPerCount * 508.8, 3.14159265 * 0.072, 1e-9);
}

}  // namespace
}  // namespace pushbench::link
