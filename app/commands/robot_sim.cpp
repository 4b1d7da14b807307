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
#include <memory>

#include "app/cli.h"
#include "camera/camera_thread.h"
#include "camera/mjpeg_server.h"
#include "camera/sim_camera.h"
#include "engine/control/scenario.h"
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
  double die_after = 0.0;      // s; 0 = never
  int camera_port = 8081;      // MJPEG over HTTP; -1 = no camera
  std::vector<double> freeze;  // AT,FOR (s): the camera sends nothing in [AT, AT+FOR)
  bool serial = false;         // a Create 2 on a pty instead of udp://
  uint64_t seed = 1;
};

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int run_robot_sim(const RobotSimCliOptions& o) {
  if (o.port < 0 || o.port > 65535) throw InputError("--port: must be in 0-65535 (0: any free)");
  if (!(o.drop >= 0.0 && o.drop < 1.0)) throw InputError("--drop: must be in [0, 1)");
  if (o.delay_ms < 0 || o.delay_ms > 10000) throw InputError("--delay-ms: must be in 0-10000");
  if (!(o.die_after >= 0.0 && o.die_after <= 1e6))
    throw InputError("--die-after: must be in [0, 1e6] s (0: never)");
  if (o.camera_port < -1 || o.camera_port > 65535)
    throw InputError("--camera-port: must be in 0-65535 (0: any free; -1: no camera)");
  if (!o.freeze.empty() && (o.freeze.size() != 2 || !(o.freeze[0] >= 0) || !(o.freeze[1] > 0)))
    throw InputError("--freeze-camera: give AT,FOR in seconds (AT >= 0, FOR > 0)");
  const Setup setup = load_setup(o.scene, o.object);
  const StartPose start = setup.scene.start_named(o.start);
  if (o.serial && (o.drop > 0.0 || o.delay_ms > 0))
    throw InputError("--drop and --delay-ms: the UDP link's; a serial line loses nothing");
  robot_sim::RobotSimOptions opt;
  opt.drop = o.drop, opt.delay_ms = o.delay_ms, opt.seed = o.seed;
  const auto log = [](const std::string& l) { std::fprintf(stderr, "robot-sim: %s\n", l.c_str()); };
  // One of the two robots: the UDP one, or a Create 2 on a pseudo-terminal.
  std::unique_ptr<robot_sim::RobotSim> udp;
  std::unique_ptr<robot_sim::Create2Sim> create2;
  try {
    if (o.serial)
      create2 =
          std::make_unique<robot_sim::Create2Sim>(setup.scene, setup.object, start, o.seed, log);
    else
      udp = std::make_unique<robot_sim::RobotSim>(setup.scene, setup.object, start,
                                                  static_cast<uint16_t>(o.port), opt, log);
  } catch (const link::LinkError& e) {
    throw InputError(std::string(o.serial ? "--serial: " : "--port: ") + e.what());
  }
  const World& world = udp ? udp->world() : create2->world();
  const auto wait = [&](int ms) { udp ? udp->wait(ms) : create2->wait(ms); };
  const auto advance_to = [&](int64_t ms) { udp ? udp->advance_to(ms) : create2->advance_to(ms); };
  // The ceiling camera: whole frames at the scene's rate, as JPEG over HTTP.
  // The loop only exposes the world; the frames are drawn and encoded on the camera's own
  // thread, so that a slow frame on a busy machine never holds up an acknowledgement.
  std::unique_ptr<camera::MjpegServer> camera_server;
  std::unique_ptr<camera::SimCamera> camera;
  std::unique_ptr<camera::CameraThread> camera_thread;
  std::atomic<int64_t> last_frame_ms{-1};  // wall ms the newest frame was sent
  const auto t0 = std::chrono::steady_clock::now();
  const auto now_ms = [t0] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                 t0)
        .count();
  };
  if (o.camera_port >= 0) {
    camera_server = std::make_unique<camera::MjpegServer>(static_cast<uint16_t>(o.camera_port));
    const uint64_t seed = o.seed ^ 0xca3e7aull;
    camera = std::make_unique<camera::SimCamera>(world, setup.scene.camera, setup.scene.goal, seed);
    camera_thread = std::make_unique<camera::CameraThread>(setup.scene.camera, seed,
                                                           [&](const GrayImage& frame, double) {
                                                             camera_server->publish(frame);
                                                             last_frame_ms = now_ms();
                                                           });
  }
  if (udp)
    std::printf("robot-sim: udp://127.0.0.1:%u (scene %s, object %s)\n", udp->port(),
                setup.scene.name.c_str(), setup.object.name.c_str());
  else
    std::printf("robot-sim: serial:%s (a Create 2, Open Interface; scene %s, object %s)\n",
                create2->device().c_str(), setup.scene.name.c_str(), setup.object.name.c_str());
  if (camera_server)
    std::printf("robot-sim: camera http://127.0.0.1:%u/stream.mjpg (%dx%d, %g fps)\n",
                camera_server->port(), setup.scene.camera.width, setup.scene.camera.height,
                setup.scene.camera.fps);
  std::fflush(stdout);
  const double frame_period_ms = 1000.0 / setup.scene.camera.fps;
  double next_frame_ms = 0.0;
  bool frozen = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  while (!g_stop) {
    wait(2);  // a datagram, or 2 ms: the physics keeps up with the wall clock
    const int64_t now = now_ms();
    advance_to(now);
    if (camera && now >= next_frame_ms) {
      next_frame_ms = std::max(next_frame_ms + frame_period_ms, static_cast<double>(now));
      const double t = now / 1000.0;
      const bool freeze = !o.freeze.empty() && t >= o.freeze[0] && t < o.freeze[0] + o.freeze[1];
      if (freeze != frozen) {
        if (freeze) camera_thread->flush();  // the frame last sent is the one it names
        std::fprintf(stderr, "robot-sim: t=%lld ms: camera %s (last frame sent at t=%lld ms)\n",
                     static_cast<long long>(now),
                     freeze ? "frozen (--freeze-camera)" : "sending again",
                     static_cast<long long>(last_frame_ms.load()));
        frozen = freeze;
      }
      // Exposed while frozen too, so that the first frame after a freeze is not from before it.
      auto due = camera->expose(world.time());
      if (!freeze && due) camera_thread->draw(std::move(*due));
    }
    if (o.die_after > 0.0 && now >= o.die_after * 1000.0) {
      std::fprintf(stderr, "robot-sim: t=%lld ms: dying (--die-after), the wheels as they were\n",
                   static_cast<long long>(now));
      std::fflush(stderr);
      std::_Exit(3);
    }
  }
  const World& w = world;
  const Pose2 R = w.robot_pose(), O = w.object_marker_pose();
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
  add_seed_option(c, o->seed, "The physics' noise and the losses");
  c->callback([o, &action] { action = [o] { return run_robot_sim(*o); }; });
}

}  // namespace pushbench::app
