#include "link/plant/create2_plant.h"

#include <termios.h>

#include "engine/core/error.h"

namespace pushbench::link {

Create2Plant::Create2Plant(const std::string& path, SceneDef scene, ObjectDef object, int answer_ms,
                           const MonotonicClock& clock)
    : LinkPlant("serial:" + path, std::move(scene), std::move(object), clock), port_([&] {
        try {
          return SerialPort::open(path);
        } catch (const LinkError& e) {
          throw InputError(std::string("--robot: ") + e.what());
        }
      }()) {
  std::vector<uint8_t> start = oi::start();
  for (const auto& part : {oi::safe(), oi::stream_sensors()})
    start.insert(start.end(), part.begin(), part.end());
  if (!port_.write(start))
    throw InputError("--robot " + url_ +
                     ": the Open Interface's start could not be written (is the robot on, and "
                     "the cable in?)");
  read_until(now_ms() + answer_ms, true);
  if (!heard_) {
    write_failed_ = true;  // best effort: the error to tell is that nobody answers
    stop_now();
    if (bytes_ > 0)
      throw InputError("--robot " + url_ + ": " + std::to_string(bytes_) +
                       " bytes came, but no Create 2 sensor stream frame (" +
                       std::to_string(parser_.bad_frames()) +
                       " bad; docs/ROBOT_LINK.md; is it a Create 2 at 115200 baud?)");
    throw InputError("--robot " + url_ + ": no Create 2 answers (no sensor stream within " +
                     std::to_string(answer_ms) + " ms; is it on, and the cable in?)");
  }
}

Create2Plant::~Create2Plant() {
  write_failed_ = true;  // best effort, and a destructor throws nothing
  stop_now();
}

void Create2Plant::send(double v, double omega, int64_t) {
  const oi::WheelSpeeds w = oi::wheel_speeds(v, omega);
  const std::vector<uint8_t> drive = oi::drive_direct(w.right, w.left);
  size_t written = 0;
  if (port_.write(drive, true, &written) || write_failed_) return;
  write_failed_ = true;
  // A short write leaves the Open Interface waiting for the rest of Drive Direct, which would
  // take the stop's bytes as speeds: zeros complete it first.
  if (written > 0 && written < drive.size())
    port_.write(std::vector<uint8_t>(drive.size() - written, 0));
  fail("robot link lost: a write to " + url_ + " failed (" + std::to_string(written) + " of " +
       std::to_string(drive.size()) +
       " bytes of Drive Direct went); the Create 2 has no deadman: check that it stands");
}

bool Create2Plant::receive(int timeout_ms, int64_t now) {
  std::vector<uint8_t> bytes;
  if (!port_.read(timeout_ms, bytes)) return false;  // gone: silence, the link is then lost
  bytes_ += static_cast<long>(bytes.size());
  if (bytes.empty()) return false;
  const std::vector<oi::Sensors> got = parser_.feed(bytes.data(), bytes.size());
  for (const oi::Sensors& s : got) {
    ++frames_;
    if (have_counts_) {
      left_ += oi::count_delta(left_count_, s.left_count) * oi::kMetresPerCount;
      right_ += oi::count_delta(right_count_, s.right_count) * oi::kMetresPerCount;
    }
    left_count_ = s.left_count, right_count_ = s.right_count, have_counts_ = true;
    bumps_ = static_cast<uint8_t>(s.bump_right | s.bump_left << 1 | s.drop_right << 2 |
                                  s.drop_left << 3);
    if (on_frame_) on_frame_(left_, right_, now);
  }
  return !got.empty();
}

}  // namespace pushbench::link
