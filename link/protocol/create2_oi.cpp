#include "link/protocol/create2_oi.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushbench::link::oi {

namespace {
// The stream's layout: each packet's id then its bytes, in this order.
constexpr std::array<std::pair<uint8_t, int>, 7> kPackets{{{kBumpsAndWheelDrops, 1},
                                                           {kCliffLeft, 1},
                                                           {kCliffFrontLeft, 1},
                                                           {kCliffFrontRight, 1},
                                                           {kCliffRight, 1},
                                                           {kLeftEncoder, 2},
                                                           {kRightEncoder, 2}}};
constexpr size_t kPayload = 7 + 1 + 1 + 1 + 1 + 1 + 2 + 2;  // ids and data: 16 bytes

void put16(std::vector<uint8_t>& b, int v) {
  const auto u = static_cast<uint16_t>(static_cast<int16_t>(v));
  b.push_back(static_cast<uint8_t>(u >> 8));
  b.push_back(static_cast<uint8_t>(u & 0xff));
}
}  // namespace

std::vector<uint8_t> start() { return {kStart}; }
std::vector<uint8_t> safe() { return {kSafe}; }

std::vector<uint8_t> drive_direct(int right_mm_s, int left_mm_s) {
  for (int v : {right_mm_s, left_mm_s})
    if (v < -kMaxWheelSpeed || v > kMaxWheelSpeed)
      throw std::invalid_argument("Drive Direct: " + std::to_string(v) +
                                  " mm/s is beyond +-500 mm/s");
  std::vector<uint8_t> b{kDriveDirect};
  put16(b, right_mm_s);
  put16(b, left_mm_s);
  return b;
}

std::vector<uint8_t> stream_sensors() {
  std::vector<uint8_t> b{kStream, static_cast<uint8_t>(kPackets.size())};
  for (const auto& [id, bytes] : kPackets) b.push_back(id);
  return b;
}

WheelSpeeds wheel_speeds(double v, double omega) {
  double right = (v + 0.5 * kWheelBase * omega) * 1000.0;  // mm/s
  double left = (v - 0.5 * kWheelBase * omega) * 1000.0;
  if (!std::isfinite(right) || !std::isfinite(left)) return {};
  const double over = std::max(std::abs(right), std::abs(left)) / kMaxWheelSpeed;
  if (over > 1.0) right /= over, left /= over;
  return {static_cast<int>(std::lround(right)), static_cast<int>(std::lround(left))};
}

std::vector<uint8_t> sensor_frame(const Sensors& s) {
  std::vector<uint8_t> f{kStreamHeader, static_cast<uint8_t>(kPayload)};
  for (const auto& [id, bytes] : kPackets) {
    f.push_back(id);
    if (id == kBumpsAndWheelDrops) {
      f.push_back(static_cast<uint8_t>(s.bump_right | s.bump_left << 1 | s.drop_right << 2 |
                                       s.drop_left << 3));
    } else if (id >= kCliffLeft && id <= kCliffRight) {
      f.push_back(s.cliff[id - kCliffLeft] ? 1 : 0);
    } else {
      const uint16_t c = id == kLeftEncoder ? s.left_count : s.right_count;
      f.push_back(static_cast<uint8_t>(c >> 8));
      f.push_back(static_cast<uint8_t>(c & 0xff));
    }
  }
  uint8_t sum = 0;
  for (uint8_t b : f) sum = static_cast<uint8_t>(sum + b);
  f.push_back(static_cast<uint8_t>(-sum));
  return f;
}

std::vector<OiCommand> CommandParser::feed(const uint8_t* data, size_t n) {
  buf_.insert(buf_.end(), data, data + n);
  std::vector<OiCommand> out;
  size_t at = 0;
  while (at < buf_.size()) {
    const uint8_t op = buf_[at];
    long need;  // data bytes after the opcode; -1: not known yet
    switch (op) {
      case kStart:
      case kSafe:
      case 132:  // Full mode
      case kStop:
        need = 0;
        break;
      case kDriveDirect:
        need = 4;
        break;
      case kStream:
        need = at + 1 < buf_.size() ? 1 + buf_[at + 1] : -1;
        break;
      case 150:  // Pause/Resume Stream
        need = 1;
        break;
      default:
        ++unknown_;
        ++at;
        continue;
    }
    if (need < 0 || at + 1 + static_cast<size_t>(need) > buf_.size()) break;
    OiCommand c;
    c.opcode = op;
    c.data.assign(buf_.begin() + static_cast<long>(at) + 1,
                  buf_.begin() + static_cast<long>(at) + 1 + need);
    out.push_back(std::move(c));
    at += 1 + static_cast<size_t>(need);
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(at));
  return out;
}

int count_delta(uint16_t before, uint16_t after) {
  return static_cast<int16_t>(static_cast<uint16_t>(after - before));
}

bool StreamParser::decode(const std::vector<uint8_t>& f, Sensors& s) const {
  // f: [19][n][payload n][checksum]
  size_t at = 2;
  for (const auto& [id, bytes] : kPackets) {
    if (f[at] != id) return false;
    ++at;
    if (id == kBumpsAndWheelDrops) {
      const uint8_t b = f[at];
      s.bump_right = b & 1, s.bump_left = b & 2, s.drop_right = b & 4, s.drop_left = b & 8;
    } else if (id >= kCliffLeft && id <= kCliffRight) {
      s.cliff[id - kCliffLeft] = f[at] != 0;
    } else {
      const uint16_t c = static_cast<uint16_t>(f[at] << 8 | f[at + 1]);
      (id == kLeftEncoder ? s.left_count : s.right_count) = c;
    }
    at += static_cast<size_t>(bytes);
  }
  return true;
}

std::vector<Sensors> StreamParser::feed(const uint8_t* data, size_t n) {
  buf_.insert(buf_.end(), data, data + n);
  std::vector<Sensors> out;
  size_t at = 0;
  while (true) {
    // The next header byte; what is before it is noise (or the tail of a dropped frame).
    while (at < buf_.size() && buf_[at] != kStreamHeader) ++at;
    if (buf_.size() - at < 2) break;
    const size_t len = buf_[at + 1];
    if (len != kPayload) {  // not our frame's length: a data byte that looked like a header
      ++bad_, ++at;
      continue;
    }
    if (buf_.size() - at < len + 3) break;  // wait for the rest
    uint8_t sum = 0;
    for (size_t i = 0; i < len + 3; ++i) sum = static_cast<uint8_t>(sum + buf_[at + i]);
    Sensors s;
    const std::vector<uint8_t> frame(buf_.begin() + static_cast<long>(at),
                                     buf_.begin() + static_cast<long>(at + len + 3));
    if (sum != 0 || !decode(frame, s)) {
      ++bad_, ++at;  // resynchronise: look for a header inside this one
      continue;
    }
    out.push_back(s);
    at += len + 3;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(at));
  return out;
}

}  // namespace pushbench::link::oi
