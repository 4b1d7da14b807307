// pushbench robot-check: the first thing to run on a new robot. Drives a short known pattern
// (forward, back, a turn each way, standing between) over the robot link, tracked by the
// camera, and reports the link's round trips and loss, the control loop's period and jitter,
// and the speeds the tracked robot actually moved at against those commanded. Exit 0 when the
// link held and every measured speed is within 20 % of its command, 1 when not.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "app/cli.h"
#include "app/hardware.h"
#include "engine/control/scenario.h"
#include "engine/core/stats.h"
#include "link/plant/create2_plant.h"
#include "link/plant/udp_plant.h"

namespace pushbench::app {

namespace {
struct RobotCheckOptions {
  std::string scene = "default";
  std::string object;
  HardwareFlags hardware;
  bool json = false;
};

struct Segment {
  const char* name;
  double v, omega;  // m/s, rad/s
  double seconds;
};

/// Least-squares slope of y over t.
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  if (n < 3) return 0.0;
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (size_t i = 0; i < t.size(); ++i)
    st += t[i], sy += y[i], stt += t[i] * t[i], sty += t[i] * y[i];
  const double d = n * stt - st * st;
  return d > 0 ? (n * sty - st * sy) / d : 0.0;
}

/// One moving segment of the pattern, measured: its JSON row; `ok` when within 20 % of command.
bool drive_segment(Rig& rig, const Segment& s, std::vector<double>& ticks,
                   nlohmann::json& segments) {
  rig.command(s.v, s.omega);
  const double t0 = rig.time();
  const Pose2 X0 = rig.state().X_WR;
  std::vector<double> t, along, heading;
  double unwrapped = X0.theta, last = X0.theta;
  while (rig.time() - t0 < s.seconds) {
    rig.tick();
    ticks.push_back(rig.time());
    const TrackedState& st = rig.state();
    if (!st.robot_fresh) continue;
    unwrapped += wrap_angle(st.X_WR.theta - last);
    last = st.X_WR.theta;
    // Past the start (latency and acceleration): the steady part of the segment.
    if (rig.time() - t0 < 0.4) continue;
    t.push_back(st.time);
    along.push_back(dot(st.X_WR.p - X0.p, unit(X0.theta)));
    heading.push_back(unwrapped);
  }
  if (s.v == 0.0 && s.omega == 0.0) return true;
  const bool linear = s.v != 0.0;
  const double measured = linear ? slope(t, along) : slope(t, heading);
  const double commanded = linear ? s.v : s.omega;
  const double ratio = measured / commanded;
  const bool ok = std::abs(ratio - 1.0) <= 0.2;
  segments.push_back({{"segment", s.name},
                      {"commanded", commanded},
                      {"measured", measured},
                      {"unit", linear ? "m/s" : "rad/s"},
                      {"ratio", ratio},
                      {"ok", ok}});
  std::fprintf(stderr, "robot-check: %-10s commanded %+.3f %s, tracked %+.3f (%.2fx)%s\n", s.name,
               commanded, linear ? "m/s" : "rad/s", measured, ratio,
               ok ? "" : "  <- off by more than 20 %");
  return ok;
}

/// Command to wheel on a Create 2 (ms): short pulses from standing at `v` (m/s), each timed from
/// the Drive Direct to the first stream frame whose encoders moved (to within the stream's 15
/// ms). UDP answers every command at once, so there the round trip bounds it.
std::vector<double> command_to_wheel(Rig& rig, link::Create2Plant& create2, double v) {
  std::vector<double> to_wheel;
  double base = 0.0;
  int64_t sent_at = -1, moved_at = -1;
  create2.set_frame_observer([&](double l, double r, int64_t now) {
    if (sent_at >= 0 && moved_at < 0 && std::abs(l + r - base) > 1e-6) moved_at = now;
  });
  for (int pulse = 0; pulse < 12; ++pulse) {
    for (int i = 0; i < 8; ++i) rig.tick();  // standing: the encoders settle
    base = create2.left() + create2.right();
    moved_at = -1;
    sent_at = static_cast<int64_t>(rig.time() * 1000.0);
    rig.command(v, 0.0);  // sent at once
    for (int i = 0; i < 8 && moved_at < 0; ++i) rig.tick();
    if (moved_at >= 0) to_wheel.push_back(static_cast<double>(moved_at - sent_at));
    sent_at = -1;
    rig.command(-v, 0.0);  // and back, so that the robot ends where it was
    for (int i = 0; i < 3; ++i) rig.tick();
    rig.command(0.0, 0.0);
  }
  create2.set_frame_observer(nullptr);
  return to_wheel;
}

/// The control loop's periods (ms) between the plant times of consecutive ticks (s).
struct LoopStats {
  size_t ticks = 0;
  std::vector<double> periods;  // ms
  double mean = 0, sd = 0;      // ms
  explicit LoopStats(const std::vector<double>& tick_times) : ticks(tick_times.size()) {
    const std::vector<double>& t = tick_times;
    for (size_t i = 1; i < t.size(); ++i) periods.push_back((t[i] - t[i - 1]) * 1000.0);
    double var = 0;
    for (double p : periods) mean += p / periods.size();
    for (double p : periods) var += (p - mean) * (p - mean) / periods.size();
    sd = std::sqrt(var);
  }
};

/// What the link did during the check: UDP's commands and round trips, or a Create 2's stream.
struct LinkFigures {
  bool udp = false;
  long sent = 0, acked = 0;      // UDP commands in the pattern
  double loss = 0;               // fraction of them unanswered
  std::vector<double> rtts;      // ms, UDP round trips
  double stream_hz = 0;          // Create 2 sensor frames per s
  long bad_frames = 0;           // Create 2 frames that failed their checksum
  std::vector<double> to_wheel;  // ms, Create 2 command to wheel

  nlohmann::json json() const {
    if (udp)
      return {{"sent", sent},
              {"acked", acked},
              {"loss", loss},
              {"rtt_p50_ms", quantile(rtts, 0.5)},
              {"rtt_p99_ms", quantile(rtts, 0.99)},
              {"rtt_max_ms", quantile(rtts, 1.0)}};
    return {{"stream_frames_per_s", stream_hz},
            {"bad_frames", bad_frames},
            {"command_to_wheel_pulses", to_wheel.size()},
            {"command_to_wheel_p50_ms", quantile(to_wheel, 0.5)},
            {"command_to_wheel_p99_ms", quantile(to_wheel, 0.99)}};
  }
};

void report(const RobotCheckOptions& o, const LinkFigures& f, const LoopStats& loop,
            const nlohmann::json& segments, bool speeds_ok) {
  if (o.json) {
    const nlohmann::json out = {{"robot", o.hardware.robot},
                                {"camera", o.hardware.camera},
                                {"link", f.json()},
                                {"loop",
                                 {{"ticks", loop.ticks},
                                  {"period_mean_ms", loop.mean},
                                  {"period_p50_ms", quantile(loop.periods, 0.5)},
                                  {"period_p99_ms", quantile(loop.periods, 0.99)},
                                  {"jitter_sd_ms", loop.sd}}},
                                {"segments", segments},
                                {"ok", speeds_ok}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  if (f.udp)
    std::printf(
        "link: %ld commands, %ld acknowledged (%.1f %% lost), round trip p50 %.2f ms, "
        "p99 %.2f ms\n",
        f.sent, f.acked, f.loss * 100, quantile(f.rtts, 0.5), quantile(f.rtts, 0.99));
  else
    std::printf(
        "link: Create 2 sensor stream at %.1f frames/s (66.7 expected), %ld bad; "
        "command to wheel p50 %.0f ms, p99 %.0f ms (%zu pulses)\n",
        f.stream_hz, f.bad_frames, quantile(f.to_wheel, 0.5), quantile(f.to_wheel, 0.99),
        f.to_wheel.size());
  std::printf("loop: %zu ticks, period %.1f ms (p50 %.1f, p99 %.1f), jitter sd %.1f ms\n",
              loop.ticks, loop.mean, quantile(loop.periods, 0.5), quantile(loop.periods, 0.99),
              loop.sd);
  std::printf("%s\n", speeds_ok ? "OK: the robot moves as commanded"
                                : "FAILED: a tracked speed is off its command by more than 20 % "
                                  "(wheel base, speed scaling, or the calibration)");
}

int run_robot_check(const RobotCheckOptions& o) {
  check_hardware(o.hardware, "truth");
  if (!o.hardware.real())
    throw InputError("--robot: required (udp://HOST:PORT or serial:/dev/ttyX)");
  const Setup setup = load_setup(o.scene, o.object);
  const RobotDef& robot = setup.scene.robot;
  std::unique_ptr<Rig> rig = make_hardware_rig(o.hardware, setup.scene, setup.object);
  // Round trips and loss where the link has them (UDP); a Create 2's stream has neither.
  auto* udp = dynamic_cast<link::UdpPlant*>(&rig->plant());
  auto* create2 = dynamic_cast<link::Create2Plant*>(&rig->plant());
  std::vector<double> rtts;  // ms
  if (udp)
    udp->set_ack_observer([&](const link::Ack&, int64_t) {
      rtts.push_back(udp->link().stats().last_rtt_us / 1000.0);
    });
  const long frames0 = create2 ? create2->frames() : 0;
  const double v = robot.max_speed, w = robot.max_turn_rate * 2.0 / 3.0;
  const Segment pattern[] = {
      {"stand", 0, 0, 1.0}, {"forward", v, 0, 2.0},     {"stand", 0, 0, 0.7},
      {"back", -v, 0, 2.0}, {"stand", 0, 0, 0.7},       {"turn left", 0, w, 1.5},
      {"stand", 0, 0, 0.7}, {"turn right", 0, -w, 1.5}, {"stand", 0, 0, 0.7}};
  const long sent0 = udp ? udp->link().stats().sent : 0;
  const long acked0 = udp ? udp->link().stats().acked : 0;
  const double t_start = rig->time();
  std::vector<double> ticks;  // plant s at each tick
  nlohmann::json segments = nlohmann::json::array();
  bool speeds_ok = true;
  std::fprintf(stderr, "robot-check: %s, camera %s; keep 15 cm clear around the robot\n",
               o.hardware.robot.c_str(), o.hardware.camera.c_str());
  for (const Segment& s : pattern) speeds_ok = drive_segment(*rig, s, ticks, segments) && speeds_ok;
  rig->command(0.0, 0.0);
  rig->tick();
  const std::vector<double> to_wheel =
      create2 ? command_to_wheel(*rig, *create2, v) : std::vector<double>{};
  // The last commands' answers may still be on their way: wait for them before counting.
  if (udp) udp->drain(100);
  LinkFigures f;
  f.udp = udp != nullptr;
  f.rtts = std::move(rtts);
  f.to_wheel = to_wheel;
  f.sent = udp ? udp->link().stats().sent - sent0 : 0;
  f.acked = udp ? udp->link().stats().acked - acked0 : 0;
  // Acknowledgements of commands sent before the pattern can come in it (a delay): at least 0.
  f.loss = f.sent > 0 ? std::max(0.0, 1.0 - static_cast<double>(f.acked) / f.sent) : 0.0;
  const double span = rig->time() - t_start;
  f.stream_hz = create2 && span > 0 ? (create2->frames() - frames0) / span : 0.0;
  f.bad_frames = create2 ? create2->bad_frames() : 0;
  report(o, f, LoopStats(ticks), segments, speeds_ok);
  return speeds_ok ? kOk : kJobFailed;
}
}  // namespace

void register_robot_check(CLI::App& app, Action& action) {
  auto o = std::make_shared<RobotCheckOptions>();
  CLI::App* c = app.add_subcommand(
      "robot-check",
      "Drive a short known pattern on a robot over its link and report round trips, loss, the "
      "loop's jitter and the tracked speeds against the commanded (the first run on a new robot)");
  c->add_option("--scene", o->scene, "Scene asset name or path (the robot's parameters)")
      ->capture_default_str();
  c->add_option("--object", o->object, "The object on the table (its marker must be seen)")
      ->required();
  add_hardware_options(c, o->hardware);
  add_json_flag(c, o->json, "Print one JSON object");
  c->callback([o, &action] { action = [o] { return run_robot_check(*o); }; });
}

}  // namespace pushbench::app
