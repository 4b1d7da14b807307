// The iRobot Create 2 Open Interface (docs/ROBOT_LINK.md, "serial:/dev/ttyXXX"), the part the
// link uses: Start, Safe mode, Drive Direct and the sensor stream of bumps, wheel drops, cliffs
// and wheel encoders, at 115200 baud. Bytes only; the serial port is the transport's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pushbench::link::oi {

constexpr uint8_t kStart = 128, kSafe = 131, kDriveDirect = 145, kStream = 148;
constexpr uint8_t kStreamHeader = 19;
// The sensor packets streamed: bumps and wheel drops (1 byte), the four cliff sensors (1 byte
// each), the left and right encoder counts (2 bytes each, unsigned, high byte first).
constexpr uint8_t kBumpsAndWheelDrops = 7, kCliffLeft = 9, kCliffFrontLeft = 10,
                  kCliffFrontRight = 11, kCliffRight = 12, kLeftEncoder = 43, kRightEncoder = 44;
constexpr int kMaxWheelSpeed = 500;   // mm/s, either way (Drive Direct's range)
constexpr double kWheelBase = 0.235;  // m between the wheels
// Wheel travel per encoder count (m): a 72 mm wheel, 508.8 counts a turn.
constexpr double kMetresPerCount = 3.14159265358979323846 * 0.072 / 508.8;

std::vector<uint8_t> start();  // [128]: the OI starts in Passive mode
std::vector<uint8_t> safe();   // [131]: Safe mode (drives; stops itself on cliffs and drops)
/// [145][right hi][right lo][left hi][left lo]: wheel speeds in mm/s, each within +-500.
/// Throws std::invalid_argument outside that.
std::vector<uint8_t> drive_direct(int right_mm_s, int left_mm_s);
/// [148][n][ids...]: the stream of the packets above, one frame every 15 ms.
std::vector<uint8_t> stream_sensors();

/// A differential-drive command (m/s, rad/s) as wheel speeds (mm/s, rounded), both scaled down
/// together where one would exceed 500 mm/s, so that the path's curvature is kept.
struct WheelSpeeds {
  int right = 0, left = 0;  // mm/s
};
WheelSpeeds wheel_speeds(double v, double omega);

/// One stream frame's sensors.
struct Sensors {
  bool bump_right = false, bump_left = false;
  bool drop_right = false, drop_left = false;
  std::array<bool, 4> cliff{};               // left, front left, front right, right
  uint16_t left_count = 0, right_count = 0;  // the encoders (wrap at 65536)
};

/// Reads the stream's bytes as they come: [19][n][id][data]...[checksum], the 8-bit sum of all
/// the frame's bytes zero. A frame with a bad checksum, a wrong length or a packet it did not
/// ask for is counted and skipped, and reading resynchronises on the next header byte.
class StreamParser {
 public:
  /// Adds bytes; returns the frames completed by them, oldest first.
  std::vector<Sensors> feed(const uint8_t* data, size_t n);
  // Header bytes since the start that began no valid frame (a damaged frame may count more
  // than once: each 19 inside it is tried as a header).
  long bad_frames() const { return bad_; }

 private:
  bool decode(const std::vector<uint8_t>& frame, Sensors& out) const;
  std::vector<uint8_t> buf_;
  long bad_ = 0;
};

/// The robot's side: one stream frame of `s` (what a Create 2 sends every 15 ms).
std::vector<uint8_t> sensor_frame(const Sensors& s);

/// The robot's side: the controller's bytes as Open Interface commands, however they are cut.
/// Opcodes it does not know are skipped (and counted); their data bytes, if any, then read as
/// opcodes, as on the robot.
struct OiCommand {
  uint8_t opcode = 0;
  std::vector<uint8_t> data;
};
class CommandParser {
 public:
  std::vector<OiCommand> feed(const uint8_t* data, size_t n);
  long unknown() const { return unknown_; }

 private:
  std::vector<uint8_t> buf_;
  long unknown_ = 0;
};
constexpr uint8_t kStop = 173;  // the OI stops (the robot goes Off, as on power-up)

/// Signed difference of two encoder readings (counts), across the 16-bit wrap.
int count_delta(uint16_t before, uint16_t after);

}  // namespace pushbench::link::oi
