// pushbench robot-sim: the simulated table's robot as its own process, served over the robot
// link's UDP line protocol (docs/ROBOT_LINK.md), in real time. It prints its address, then logs
// every change of what the wheels do, with the robot's clock, to stderr. SIGINT/SIGTERM end it
// (exit 0); --die-after ends it abruptly (exit 3), as a robot that loses power.
#include "robot_sim/robot_sim.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>

#include "app/cli.h"
#include "camera/camera_thread.h"
#include "camera/mjpeg_server.h"
#include "camera/sim_camera.h"
#include "engine/control/scenario.h"
#include "link/protocol/link_key.h"
#include "robot_sim/create2_sim.h"

namespace pushbench::app {

namespace {
struct RobotSimCliOptions {
  std::string scene = "default";
  std::string object;
  std::string start;
  int port = 9000;
  double drop = 0.0;
  int delay_ms = 0;
  double die_after = 0.0;          // s; 0 = never
  int camera_port = 8081;          // MJPEG over HTTP; -1 = no camera
  std::vector<double> freeze;      // AT,FOR (s): the camera sends nothing in [AT, AT+FOR)
  bool serial = false;             // a Create 2 on a pty instead of udp://
  std::string key;                 // PB2's key file
  bool insecure_link = false;      // PB1 instead, unauthenticated
  std::string bind = "127.0.0.1";  // the UDP port's interface
  uint64_t seed = 1;
};

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

void check_options(const RobotSimCliOptions& o) {
  if (o.port < 0 || o.port > 65535) throw InputError("--port: must be in 0-65535 (0: any free)");
  if (!(o.drop >= 0.0 && o.drop < 1.0)) throw InputError("--drop: must be in [0, 1)");
  if (o.delay_ms < 0 || o.delay_ms > 10000) throw InputError("--delay-ms: must be in 0-10000");
  if (!(o.die_after >= 0.0 && o.die_after <= 1e6))
    throw InputError("--die-after: must be in [0, 1e6] s (0: never)");
  if (o.camera_port < -1 || o.camera_port > 65535)
    throw InputError("--camera-port: must be in 0-65535 (0: any free; -1: no camera)");
  if (!o.freeze.empty() && (o.freeze.size() != 2 || !(o.freeze[0] >= 0) || !(o.freeze[1] > 0)))
    throw InputError("--freeze-camera: give AT,FOR in seconds (AT >= 0, FOR > 0)");
  if (o.serial && (o.drop > 0.0 || o.delay_ms > 0))
    throw InputError("--drop and --delay-ms: the UDP link's; a serial line loses nothing");
  if (o.serial && (!o.key.empty() || o.insecure_link))
    throw InputError(
        "--key and --insecure-link: the UDP link's; a Create 2's serial cable has no "
        "key");
  if (!o.serial && !o.key.empty() && o.insecure_link)
    throw InputError("--key and --insecure-link: give one of them");
  if (!o.serial && o.key.empty() && !o.insecure_link)
    throw InputError(
        "--key FILE: the link's key (pushbench robot-key --out FILE makes one; the "
        "controller takes the same file), or --insecure-link to speak PB1 without one");
}

/// One of the two robots: the UDP one, or a Create 2 on a pseudo-terminal.
class SimRobot {
 public:
  SimRobot(const RobotSimCliOptions& o, const Setup& setup, const StartPose& start)
      : bind_(o.bind == "localhost" ? "127.0.0.1" : o.bind) {
    robot_sim::RobotSimOptions opt;
    opt.drop = o.drop, opt.delay_ms = o.delay_ms, opt.seed = o.seed;
    opt.bind = o.bind;
    if (!o.key.empty()) opt.key = link::load_key(o.key);
    const auto log = [](const std::string& l) {
      std::fprintf(stderr, "robot-sim: %s\n", l.c_str());
    };
    try {
      if (o.serial)
        create2_ =
            std::make_unique<robot_sim::Create2Sim>(setup.scene, setup.object, start, o.seed, log);
      else
        udp_ = std::make_unique<robot_sim::RobotSim>(setup.scene, setup.object, start,
                                                     static_cast<uint16_t>(o.port), opt, log);
    } catch (const link::LinkError& e) {
      throw InputError(std::string(o.serial ? "--serial: " : "--port/--bind: ") + e.what());
    }
    if (!o.serial && o.insecure_link && !link::is_loopback(o.bind))
      std::fprintf(stderr,
                   "robot-sim: warning: --insecure-link on %s: PB1 has no authentication; anyone "
                   "who can reach this port can drive the robot (use --key)\n",
                   o.bind.c_str());
  }
  const World& world() const { return udp_ ? udp_->world() : create2_->world(); }
  /// Until a datagram (or serial bytes) arrive, at most `ms`.
  void wait(int ms) { udp_ ? udp_->wait(ms) : create2_->wait(ms); }
  /// Runs the physics up to the link's clock `ms`.
  void advance_to(int64_t ms) { udp_ ? udp_->advance_to(ms) : create2_->advance_to(ms); }
  /// Where a controller reaches it, as robot-sim prints it.
  std::string address() const {
    if (udp_)
      return "udp://" + (bind_ == "0.0.0.0" ? std::string("127.0.0.1") : bind_) + ":" +
             std::to_string(udp_->port());
    return "serial:" + create2_->device();
  }
  bool serial() const { return create2_ != nullptr; }
  /// PB2's refusals in words ("" for PB1 and serial robots).
  std::string refusals() const {
    if (!udp_ || udp_->refused() == 0) return "";
    using R = link::RobotSessions::Refusal;
    const auto n = [&](R r) { return std::to_string(udp_->refused(r)); };
    return std::to_string(udp_->refused()) + " refused in all (" + n(R::kMalformed) +
           " malformed, " + n(R::kBadKey) + " HELLO of another key, " + n(R::kForeignSession) +
           " of no open session, " + n(R::kWrongPeer) + " from another address, " + n(R::kBadMac) +
           " with a bad MAC, " + n(R::kOld) + " old seq answered)";
  }

 private:
  std::unique_ptr<robot_sim::RobotSim> udp_;
  std::unique_ptr<robot_sim::Create2Sim> create2_;
  std::string bind_;
};

/// The ceiling camera: whole frames at the scene's rate, as JPEG over HTTP. The loop only exposes
/// the world; the frames are drawn and encoded on the camera's own thread, so that a slow frame
/// on a busy machine never holds up an acknowledgement.
class CameraFeed {
 public:
  CameraFeed(const RobotSimCliOptions& o, const Setup& setup, const World& world,
             std::function<int64_t()> now_ms)
      : now_ms_(std::move(now_ms)),
        freeze_(o.freeze),
        period_ms_(1000.0 / setup.scene.camera.fps),
        server_(static_cast<uint16_t>(o.camera_port)),
        camera_(world, setup.scene.camera, setup.scene.goal, o.seed ^ 0xca3e7aull),
        thread_(setup.scene.camera, o.seed ^ 0xca3e7aull, [this](const GrayImage& frame, double) {
          server_.publish(frame);
          last_frame_ms_ = now_ms_();
        }) {}
  uint16_t port() const { return server_.port(); }

  /// At the loop's wall clock `now` (ms): exposes a frame when one is due, unless --freeze-camera
  /// holds it back now.
  void tick(int64_t now, const World& world) {
    if (now < next_ms_) return;
    next_ms_ = std::max(next_ms_ + period_ms_, static_cast<double>(now));
    const double t = now / 1000.0;
    const bool freeze = !freeze_.empty() && t >= freeze_[0] && t < freeze_[0] + freeze_[1];
    if (freeze != frozen_) {
      if (freeze) thread_.flush();  // the frame last sent is the one it names
      std::fprintf(stderr, "robot-sim: t=%lld ms: camera %s (last frame sent at t=%lld ms)\n",
                   static_cast<long long>(now),
                   freeze ? "frozen (--freeze-camera)" : "sending again",
                   static_cast<long long>(last_frame_ms_.load()));
      frozen_ = freeze;
    }
    // Exposed while frozen too, so that the first frame after a freeze is not from before it.
    auto due = camera_.expose(world.time());
    if (!freeze && due) thread_.draw(std::move(*due));
  }

 private:
  const std::function<int64_t()> now_ms_;  // the loop's wall clock (ms)
  const std::vector<double> freeze_;       // AT, FOR (s)
  const double period_ms_;                 // ms between frames
  double next_ms_ = 0.0;                   // ms, when the next frame is due
  bool frozen_ = false;
  std::atomic<int64_t> last_frame_ms_{-1};  // wall ms the newest frame was sent
  camera::MjpegServer server_;
  camera::SimCamera camera_;
  camera::CameraThread thread_;  // last: it stops before what it uses goes
};

int run_robot_sim(const RobotSimCliOptions& o) {
  check_options(o);
  const Setup setup = load_setup(o.scene, o.object);
  const StartPose start = setup.scene.start_named(o.start);
  SimRobot robot(o, setup, start);
  const World& world = robot.world();
  const auto t0 = std::chrono::steady_clock::now();
  const auto now_ms = [t0] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                 t0)
        .count();
  };
  std::unique_ptr<CameraFeed> camera;
  if (o.camera_port >= 0) camera = std::make_unique<CameraFeed>(o, setup, world, now_ms);
  if (robot.serial())
    std::printf("robot-sim: %s (a Create 2, Open Interface; scene %s, object %s)\n",
                robot.address().c_str(), setup.scene.name.c_str(), setup.object.name.c_str());
  else
    std::printf("robot-sim: %s (scene %s, object %s; %s)\n", robot.address().c_str(),
                setup.scene.name.c_str(), setup.object.name.c_str(),
                o.insecure_link ? "PB1, unauthenticated" : "PB2 with --key");
  if (camera)
    std::printf("robot-sim: camera http://127.0.0.1:%u/stream.mjpg (%dx%d, %g fps)\n",
                camera->port(), setup.scene.camera.width, setup.scene.camera.height,
                setup.scene.camera.fps);
  std::fflush(stdout);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  while (!g_stop) {
    robot.wait(2);  // a datagram, or 2 ms: the physics keeps up with the wall clock
    const int64_t now = now_ms();
    robot.advance_to(now);
    if (camera) camera->tick(now, world);
    if (o.die_after > 0.0 && now >= o.die_after * 1000.0) {
      std::fprintf(stderr, "robot-sim: t=%lld ms: dying (--die-after), the wheels as they were\n",
                   static_cast<long long>(now));
      std::fflush(stderr);
      std::_Exit(3);
    }
  }
  if (const std::string r = robot.refusals(); !r.empty())
    std::fprintf(stderr, "robot-sim: t=%lld ms: %s\n", static_cast<long long>(now_ms()), r.c_str());
  const Pose2 R = world.robot_pose(), O = world.object_marker_pose();
  std::fprintf(stderr,
               "robot-sim: t=%lld ms: signal, stopping; true poses: robot %.4f,%.4f,%.4f object "
               "marker %.4f,%.4f,%.4f (m, rad)\n",
               static_cast<long long>(now_ms()), R.p.x, R.p.y, R.theta, O.p.x, O.p.y, O.theta);
  return 0;
}
}  // namespace

void register_robot_sim(CLI::App& app, Action& action) {
  auto o = std::make_shared<RobotSimCliOptions>();
  CLI::App* c =
      app.add_subcommand("robot-sim",
                         "The simulated robot as its own process, served over the UDP robot link "
                         "(docs/ROBOT_LINK.md) in real time; logs what its wheels do to stderr");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, true);
  add_start_option(c, o->start, "Named start pose of the scene (default start if omitted)");
  c->add_option("--port", o->port, "UDP port to serve on (0: any free one; printed)")
      ->capture_default_str();
  c->add_option("--drop", o->drop, "Fraction of datagrams lost, each way")->capture_default_str();
  c->add_option("--delay-ms", o->delay_ms, "Delay added to every datagram, each way (ms)")
      ->capture_default_str();
  c->add_option("--die-after", o->die_after,
                "End abruptly after this many seconds, exit 3 (0: never)")
      ->capture_default_str();
  c->add_option("--camera-port", o->camera_port,
                "HTTP port of the ceiling camera's MJPEG stream, /stream.mjpg (0: any free; -1: "
                "no camera)")
      ->capture_default_str();
  c->add_option("--freeze-camera", o->freeze,
                "AT,FOR: the camera sends no frame from AT s for FOR s (a frozen camera)")
      ->delimiter(',')
      ->expected(2);
  c->add_flag("--serial", o->serial,
              "Serve the robot as an iRobot Create 2 on a pseudo-terminal it creates and prints "
              "(serial:/dev/pts/N) instead of over UDP");
  c->add_option("--key", o->key,
                "The link's shared key (pushbench robot-key --out FILE; the controller takes the "
                "same file): PB2, obeying only its sessions");
  c->add_flag("--insecure-link", o->insecure_link,
              "Speak PB1 without a key instead: anyone who reaches the port drives the robot");
  c->add_option("--bind", o->bind,
                "The interface the UDP port listens on (0.0.0.0: every one; the camera stays on "
                "127.0.0.1)")
      ->capture_default_str();
  add_seed_option(c, o->seed, "The physics' noise and the losses");
  c->callback([o, &action] { action = [o] { return run_robot_sim(*o); }; });
}

}  // namespace pushbench::app
