// The controller on real hardware: `--robot udp://HOST:PORT` (with `--key FILE`, or
// `--insecure-link`), `--camera SOURCE` and `--calibration FILE` on deliver, collect, serve and
// robot-check. A rig made from them drives the robot over
// its link in real time and tracks it with AprilTag on the camera's frames.
#pragma once

#include <memory>
#include <string>

#include "engine/control/rig.h"

namespace CLI {
class App;
}

namespace pushbench::app {

struct HardwareFlags {
  std::string robot;           // "udp://HOST:PORT" ("": the simulated table in this process)
  std::string camera;          // /dev/videoN, N, http://HOST:PORT/PATH (MJPEG) or a video file
  std::string calibration;     // camera calibration JSON (pushbench track calibrate)
  std::string key;             // udp://: the link's key file (PB2); pushbench robot-key makes one
  bool insecure_link = false;  // udp://: PB1, unauthenticated, for firmware without PB2
  bool real() const { return !robot.empty(); }
};

void add_hardware_options(CLI::App* c, HardwareFlags& f);
/// Checks the flags together (and against --tracker); throws InputError naming the flag.
void check_hardware(const HardwareFlags& f, const std::string& tracker);

/// A rig on the robot at f.robot, tracked on f.camera's frames through f.calibration, with the
/// scene's geometry and the object's description. Waits up to 5 s for the first frame with all
/// three markers' robot and object seen. Throws InputError naming what is wrong.
std::unique_ptr<Rig> make_hardware_rig(const HardwareFlags& f, const SceneDef& scene,
                                       const ObjectDef& object);

}  // namespace pushbench::app
