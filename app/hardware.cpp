#include "app/hardware.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <optional>

#include "camera/live_source.h"
#include "camera/mjpeg_source.h"
#include "camera/video_source.h"
#include "engine/core/error.h"
#include "engine/tracking/apriltag_tracker.h"
#include "engine/tracking/camera_model.h"
#include "link/plant/create2_plant.h"
#include "link/plant/udp_plant.h"
#include "link/protocol/link_key.h"

namespace pushbench::app {

void add_hardware_options(CLI::App* c, HardwareFlags& f) {
  c->add_option("--robot", f.robot,
                "A robot over its link, in real time: udp://HOST:PORT or serial:/dev/ttyX (an "
                "iRobot Create 2; docs/ROBOT_LINK.md; pushbench robot-sim serves either). Needs "
                "--camera and --calibration");
  c->add_option("--camera", f.camera,
                "With --robot: the ceiling camera, /dev/videoN, N, http://HOST:PORT/PATH "
                "(MJPEG) or a video file");
  c->add_option("--calibration", f.calibration,
                "With --camera: its calibration JSON (pushbench track calibrate)");
  c->add_option("--key", f.key,
                "With --robot udp://: the link's shared key, a file of 32 bytes only you may read "
                "(pushbench robot-key --out FILE makes one; give the robot the same file). The "
                "link is then PB2: only holders of the key can drive the robot");
  c->add_flag("--insecure-link", f.insecure_link,
              "With --robot udp:// instead of --key: PB1, for firmware that cannot do PB2. "
              "Anyone who can reach the robot can drive it; on another machine than this one a "
              "warning says so");
}

void check_hardware(const HardwareFlags& f, const std::string& tracker) {
  if (!f.real()) {
    if (!f.camera.empty() || !f.calibration.empty())
      throw InputError("--camera and --calibration go with --robot (a real or robot-sim robot)");
    if (!f.key.empty() || f.insecure_link)
      throw InputError("--key and --insecure-link go with --robot udp://HOST:PORT");
    return;
  }
  if (f.robot.rfind("udp://", 0) != 0 && f.robot.rfind("serial:", 0) != 0)
    throw InputError("--robot: '" + f.robot + "' is neither udp://HOST:PORT nor serial:/dev/ttyX");
  if (f.robot == "serial:") throw InputError("--robot serial: needs the port, serial:/dev/ttyX");
  if (f.robot.rfind("serial:", 0) == 0 && (!f.key.empty() || f.insecure_link))
    throw InputError(
        "--key and --insecure-link: the udp:// link's; a Create 2's serial cable "
        "has no key (whoever holds the cable drives it; docs/ROBOT_LINK.md)");
  if (f.robot.rfind("udp://", 0) == 0) {
    if (!f.key.empty() && f.insecure_link)
      throw InputError("--key and --insecure-link: give one of them");
    if (f.key.empty() && !f.insecure_link)
      throw InputError("--robot " + f.robot +
                       ": needs --key FILE, the key the robot was given (pushbench robot-key "
                       "--out FILE makes one), or --insecure-link for a robot that speaks only "
                       "PB1 (docs/ROBOT_LINK.md)");
    if (!f.key.empty()) link::load_key(f.key);  // a bad key file is told before anything starts
  }
  if (f.camera.empty())
    throw InputError("--robot: needs --camera (the robot's pose comes from the ceiling camera)");
  if (f.calibration.empty())
    throw InputError("--camera: needs --calibration FILE (pushbench track calibrate)");
  if (tracker != "truth")
    throw InputError("--tracker: with --robot the tracker is the camera's; leave --tracker out");
}

namespace {
/// PB1 beyond this machine: one line saying what anyone on the network can do.
void warn_if_insecure(const HardwareFlags& f) {
  if (!f.insecure_link) return;
  std::string host;
  try {
    host = link::parse_udp_url(f.robot).host;
  } catch (const link::LinkError&) {
    return;  // the plant says what is wrong with the url
  }
  if (link::is_loopback(host)) return;
  std::fprintf(stderr,
               "warning: --insecure-link to %s: PB1 has no authentication; anyone who can reach "
               "%s can drive the robot, and anyone on the way can read and replay its commands "
               "(use --key; docs/ROBOT_LINK.md)\n",
               f.robot.c_str(), host.c_str());
}
}  // namespace

std::unique_ptr<Rig> make_hardware_rig(const HardwareFlags& f, const SceneDef& scene,
                                       const ObjectDef& object) {
  std::optional<link::LinkKey> key;
  if (!f.key.empty()) key = link::load_key(f.key);
  const CameraModel model = load_calibration(f.calibration);
  std::unique_ptr<FrameSource> source;
  // A stream or a device says when a frame came: each tick then reads one just come (the
  // deadman counts from it). A file is read a frame a period.
  std::function<bool()> frame_ready;
  if (camera::is_http_url(f.camera)) {
    auto m = std::make_unique<camera::MjpegSource>(f.camera);
    frame_ready = [s = m.get()] { return s->frame_waiting(); };
    source = std::move(m);
  } else {
    auto video = std::make_unique<camera::VideoSource>(f.camera, model.width, model.height);
    if (video->is_file()) {
      source = std::move(video);  // a recording: read a frame a tick, as `track` plays it
    } else {
      // A device: read on its own thread, the newest frame kept, ticks on its frames.
      auto live = std::make_unique<camera::LiveSource>(std::move(video));
      frame_ready = [s = live.get()] { return s->frame_waiting(); };
      source = std::move(live);
    }
  }
  CameraTrackerOptions o;
  o.detector.family = scene.camera.family;
  auto tracker = std::make_unique<AprilTagTracker>(
      std::move(source), model,
      MarkerIds{scene.robot.marker_id, object.marker.id, scene.goal_marker_id}, o);
  AprilTagTracker* tr = tracker.get();
  std::unique_ptr<link::LinkPlant> plant;
  if (f.robot.rfind("serial:", 0) == 0) {
    plant = std::make_unique<link::Create2Plant>(f.robot.substr(7), scene, object);
  } else {
    warn_if_insecure(f);
    plant = std::make_unique<link::UdpPlant>(f.robot, scene, object, 1000, steady_clock(), key);
  }
  if (frame_ready) plant->set_frame_clock(std::move(frame_ready));
  // The robot stands (the plant sends STOP each period, which keeps the link alive) until the
  // camera sees it and the object: a robot must not be driven before it can be seen.
  bool seen = false;
  for (;;) {
    plant->advance(scene.substeps());
    const double t = plant->time();
    const TrackedState s = tr->update(t);
    const GrayImage& frame = tr->last_frame();
    if (frame.width > 0 && (frame.width != model.width || frame.height != model.height))
      throw InputError("--camera " + f.camera + ": frames are " + std::to_string(frame.width) +
                       "x" + std::to_string(frame.height) + " px, " + f.calibration +
                       " was calibrated for " + std::to_string(model.width) + "x" +
                       std::to_string(model.height));
    if (s.robot_fresh && s.object_fresh) {
      seen = true;
      break;
    }
    if (t > 5.0) break;
  }
  if (!seen)
    throw InputError("--camera " + f.camera + ": robot marker " +
                     std::to_string(scene.robot.marker_id) + " and object marker " +
                     std::to_string(object.marker.id) + " not both seen within 5 s (" +
                     std::to_string(tr->stats().frames) + " frames read)");
  return std::make_unique<Rig>(std::move(plant), std::move(tracker));
}

}  // namespace pushbench::app
