#include "robot_sim/create2_sim.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "robot_sim/robot_sim.h"  // step_with_odometry

namespace pushbench::robot_sim {

namespace oi = link::oi;

Create2Sim::Create2Sim(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                       uint64_t seed, std::function<void(const std::string&)> log)
    : world_(std::make_unique<World>(scene, object, start, WorldOptions{.seed = seed})),
      master_(link::SerialPort::open_pty(&slave_)),
      log_(std::move(log)) {
  slave_fd_ = ::open(slave_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
}

Create2Sim::~Create2Sim() {
  if (slave_fd_ >= 0) ::close(slave_fd_);
}

void Create2Sim::wait(int timeout_ms) { master_.read(timeout_ms, inbox_); }

void Create2Sim::apply(const oi::OiCommand& c, int64_t at) {
  const std::string t = "t=" + std::to_string(at) + " ms: ";
  switch (c.opcode) {
    case oi::kStart:
      mode_ = Mode::kPassive;
      log_(t + "OI started (Passive)");
      break;
    case oi::kSafe:
    case 132:
      if (mode_ == Mode::kOff) {
        log_(t + "Safe/Full before Start: ignored, as by a Create 2");
        break;
      }
      mode_ = Mode::kSafe;
      log_(t + "Safe mode");
      break;
    case oi::kStop:
      mode_ = Mode::kOff;
      streaming_ = false;
      right_mm_s_ = left_mm_s_ = 0;
      log_(t + "OI stopped");
      break;
    case oi::kStream:
      streaming_ = true;
      next_frame_ms_ = at;
      break;
    case 150:
      streaming_ = !c.data.empty() && c.data[0] != 0;
      break;
    case oi::kDriveDirect: {
      if (mode_ != Mode::kSafe) {
        log_(t + "Drive Direct outside Safe/Full mode: ignored, as by a Create 2");
        break;
      }
      const auto s16 = [&](int i) {
        return static_cast<int16_t>(static_cast<uint16_t>(c.data[i] << 8 | c.data[i + 1]));
      };
      right_mm_s_ = std::clamp<int>(s16(0), -oi::kMaxWheelSpeed, oi::kMaxWheelSpeed);
      left_mm_s_ = std::clamp<int>(s16(2), -oi::kMaxWheelSpeed, oi::kMaxWheelSpeed);
      break;
    }
    default:
      break;
  }
}

void Create2Sim::step_to(int64_t ms) {
  const double dt = world_->time_step();
  const double half_base = 0.5 * oi::kWheelBase;
  while (world_->time() + 0.5 * dt <= 1e-3 * static_cast<double>(ms)) {
    const auto at = static_cast<int64_t>(std::floor(world_->time() * 1000.0));
    // The stream: a frame every 15 ms of the robot's clock.
    if (streaming_ && at >= next_frame_ms_) {
      next_frame_ms_ += 15;
      if (next_frame_ms_ <= at) next_frame_ms_ = at + 15;
      oi::Sensors s;
      s.bump_left = s.bump_right = world_->robot_touches_object();  // the bumper pushes
      s.left_count = static_cast<uint16_t>(std::lround(left_ / oi::kMetresPerCount) & 0xffff);
      s.right_count = static_cast<uint16_t>(std::lround(right_ / oi::kMetresPerCount) & 0xffff);
      master_.write(oi::sensor_frame(s), false);
    }
    const double v = 0.5 * (right_mm_s_ + left_mm_s_) / 1000.0;
    const double omega = (right_mm_s_ - left_mm_s_) / 1000.0 / oi::kWheelBase;
    const bool stopped = right_mm_s_ == 0 && left_mm_s_ == 0;
    if (stopped != was_stopped_) {
      char b[96];
      if (stopped)
        std::snprintf(b, sizeof b, "stopped (Drive Direct 0 0)");
      else
        std::snprintf(b, sizeof b, "driving v=%.3f m/s omega=%.3f rad/s", v, omega);
      log_("t=" + std::to_string(at) + " ms: " + b);
      was_stopped_ = stopped;
    }
    step_with_odometry(*world_, v, omega, half_base, left_, right_);
  }
}

void Create2Sim::advance_to(int64_t now_ms) {
  master_.read(0, inbox_);
  if (!inbox_.empty()) {
    const long unknown = parser_.unknown();
    step_to(now_ms);  // the bytes came at some moment up to now: they take effect now
    for (const oi::OiCommand& c : parser_.feed(inbox_.data(), inbox_.size())) apply(c, now_ms);
    if (parser_.unknown() > unknown)
      log_("t=" + std::to_string(now_ms) + " ms: skipped " +
           std::to_string(parser_.unknown() - unknown) + " bytes that are no OI opcode");
    inbox_.clear();
  }
  step_to(now_ms);
}

}  // namespace pushbench::robot_sim
