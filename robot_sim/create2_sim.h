// The simulated robot as an iRobot Create 2 on a pseudo-terminal (robot-sim --serial): the
// Open Interface as the controller's Create2Plant speaks it (Start, Safe, Drive Direct, the
// sensor stream every 15 ms; docs/ROBOT_LINK.md), stepping the physics on the clock it is
// given and logging what the wheels do, like RobotSim over UDP. Like a real Create 2 it has
// no deadman: the last Drive Direct holds.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "engine/sim/world.h"
#include "link/protocol/create2_oi.h"
#include "link/transport/serial_port.h"

namespace pushbench::robot_sim {

class Create2Sim {
 public:
  Create2Sim(const SceneDef& scene, const ObjectDef& object, const StartPose& start, uint64_t seed,
             std::function<void(const std::string&)> log);
  ~Create2Sim();
  Create2Sim(const Create2Sim&) = delete;
  Create2Sim& operator=(const Create2Sim&) = delete;
  /// The path a controller opens (serial:PATH).
  const std::string& device() const { return slave_; }
  /// Takes the bytes that have come, and steps the physics up to `now_ms` (ms since start).
  void advance_to(int64_t now_ms);
  void wait(int timeout_ms);  // waits up to this long for bytes
  const World& world() const { return *world_; }

 private:
  void apply(const link::oi::OiCommand& c, int64_t at_ms);
  void step_to(int64_t ms);
  std::unique_ptr<World> world_;
  std::string slave_;  // before master_, which fills it
  link::SerialPort master_;
  int slave_fd_ = -1;  // held open, so that the line stays up between controllers
  link::oi::CommandParser parser_;
  std::vector<uint8_t> inbox_;
  std::function<void(const std::string&)> log_;
  enum class Mode { kOff, kPassive, kSafe } mode_ = Mode::kOff;
  bool streaming_ = false;
  int right_mm_s_ = 0, left_mm_s_ = 0;
  int64_t next_frame_ms_ = 0;
  double left_ = 0.0, right_ = 0.0;  // wheel travel (m)
  bool was_stopped_ = true;
};

}  // namespace pushbench::robot_sim
