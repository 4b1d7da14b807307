// The robot link's UDP line protocol (docs/ROBOT_LINK.md, "udp://HOST:PORT"): one ASCII line a
// datagram. This is its text, both ways, and nothing of sockets: the robot process and the
// controller's link share it, and a firmware author can test against it.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pushbench::link {

/// A datagram that is not a message of the protocol: what is wrong, and where in the line.
struct ProtocolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Controller to robot.
struct Command {
  enum class Kind { kVelocity, kStop, kHeartbeat };
  Kind kind = Kind::kStop;
  uint32_t seq = 0;    // 1, 2, ...: the robot ignores one not above the last it took
  double v = 0.0;      // forward speed (m/s), within +-kMaxSpeed; kVelocity only
  double omega = 0.0;  // turn rate (rad/s, counter-clockwise), within +-kMaxTurnRate
};

/// Robot to controller: its answer to every command, and what it measured.
struct Ack {
  uint32_t seq = 0;      // the command answered
  uint64_t t_ms = 0;     // the robot's own clock (ms), for latency against its previous acks
  double left = 0.0;     // the left wheel's travel since the robot started (m, forward +)
  double right = 0.0;    // the right wheel's (m)
  uint8_t bumps = 0;     // bit 0 bumper right, 1 bumper left, 2 wheel drop right, 3 left
  bool stopped = false;  // standing: told to stop, or no velocity command for kDeadman_ms
};

// The bits of Ack::bumps.
constexpr uint8_t kBumpRight = 1, kBumpLeft = 2, kBumpWheelDropRight = 4, kBumpWheelDropLeft = 8;

constexpr double kMaxSpeed = 1.0;      // m/s: well above any robot this drives (5 cm/s)
constexpr double kMaxTurnRate = 10.0;  // rad/s
constexpr int kDeadman_ms = 200;       // the robot stops this long after the last velocity
constexpr size_t kMaxLine = 128;       // bytes a datagram may hold

std::string format(const Command& c);  // e.g. "PB1 VEL 17 0.050000 -0.300000\n"
std::string format(const Ack& a);      // e.g. "PB1 ACK 17 5120 0.012500 0.013000 0 0\n"
/// Parse one datagram; throws ProtocolError naming the field and the text at fault.
Command parse_command(std::string_view datagram);
Ack parse_ack(std::string_view datagram);

// The pieces both protocol versions share (PB2 carries PB1's messages inside its session lines).
/// A message without its name or newline: "VEL 17 0.050000 -0.300000", "ACK 17 5120 ...".
std::string body(const Command& c);
std::string body(const Ack& a);
/// A line's fields: single spaces between them, printable ASCII, at most `max_bytes`, an
/// optional newline at the end, and `magic` first. Throws ProtocolError naming what is wrong.
std::vector<std::string_view> line_fields(std::string_view datagram, std::string_view magic,
                                          size_t max_bytes);
/// A message from its type on (`f[0]` is VEL, STOP, HB or ACK); `around` is how many fields the
/// line has besides them, so that an error counts the line's fields.
Command command_of(std::span<const std::string_view> f, size_t around);
Ack ack_of(std::span<const std::string_view> f, size_t around);
/// `s` quoted for an error message: its first 40 bytes, unprintable ones as '?'.
std::string quoted(std::string_view s);

}  // namespace pushbench::link
