// pushbench serve: the operator's workbench. One engine thread (the session), one render thread
// (the view with its ImGui panels, as JPEG), and the command socket (HTTP + WebSocket) with the
// browser page. SIGINT/SIGTERM stop the robot, finish the strategy file and exit 0.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/random.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "app/cli.h"
#include "app/hardware.h"
#include "app/jobs.h"
#include "app/render_flags.h"
#include "engine/api/params.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/experiment/provision.h"
#include "engine/scene/assets.h"
#include "serve/serve_app.h"
#include "serve/stop_signals.h"

namespace pushbench::app {

namespace fs = std::filesystem;

namespace {

struct ServeOptions {
  std::string scene = "default";
  std::string object = "L-shape";
  std::string start;
  std::string strategy;
  std::string strategies = "out/strategies";
  std::string tracker = "truth";
  HardwareFlags hardware;
  std::string bind = "127.0.0.1";
  int port = 8080;
  std::string token;
  std::string token_file;  // a file holding the token (not in `ps`, unlike --token)
  bool no_token = false;
  std::vector<std::string> allow_hosts;
  double speed = 1.0;
  uint64_t seed = 1;
  int width = 1280, height = 720;
  double fps = 0;  // 0 = the scene camera's rate
  int jpeg_quality = 80;
  int max_viewers = 16;
  int max_connections = 64;
  std::string tls_cert, tls_key;  // PEM files: serve HTTPS
  std::string gl;
  std::string web;
  bool no_sync = false;
  bool no_panels = false;
  int collect_first = 0;  // collect a strategy of this many samples first when none is valid
};

/// 24 bytes from the kernel's random source (getrandom), as 48 hex digits.
std::string random_token() {
  unsigned char bytes[24];
  size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(std::string("getrandom: ") + std::strerror(errno));
    got += static_cast<size_t>(n);
  }
  static const char* hexd = "0123456789abcdef";
  std::string t;
  for (unsigned char v : bytes) {
    t += hexd[v >> 4];
    t += hexd[v & 15];
  }
  return t;
}

/// A token given, and where it came from (for the errors that refuse it).
struct GivenToken {
  std::string token;   // "" when none is given
  std::string source;  // "--token", "--token-file" or "PUSHBENCH_TOKEN"
};

/// The token given without a random one: --token, else --token-file (its first line; a file
/// others can read is refused), else $PUSHBENCH_TOKEN.
GivenToken given_token(const ServeOptions& o) {
  if (!o.token.empty() && !o.token_file.empty())
    throw InputError("--token and --token-file: give one of them");
  if (!o.token.empty()) return {o.token, "--token"};
  if (!o.token_file.empty()) {
    require_private_file(o.token_file, "--token-file");
    std::string t = read_text_file(o.token_file);
    t = t.substr(0, t.find_first_of("\r\n"));
    if (t.empty())
      throw InputError("--token-file " + o.token_file + ": no token in its first line");
    return {t, "--token-file"};
  }
  if (const char* env = std::getenv("PUSHBENCH_TOKEN"); env && *env)
    return {env, "PUSHBENCH_TOKEN"};
  return {};
}

bool loopback(const std::string& bind) {
  return bind == "127.0.0.1" || bind == "::1" || bind.rfind("127.", 0) == 0;
}

/// Checks the flags; the access token to use ("" with --no-token).
std::string checked_token(const ServeOptions& o) {
  if (const std::string p = range_problem(param::kSpeed, o.speed, "--"); !p.empty())
    throw InputError(p);
  if (o.port < 0 || o.port > 65535)
    throw InputError("--port: must be in [0, 65535] (0 = any free port)");
  if (o.width < 640 || o.height < 360 || o.width > 3840 || o.height > 2160)
    throw InputError("--width/--height: the view must be 640x360 to 3840x2160 px");
  if (o.fps < 0 || o.fps > 120 || std::isnan(o.fps))
    throw InputError("--fps: must be in (0, 120] (0 = the camera rate)");
  if (o.jpeg_quality < 10 || o.jpeg_quality > 100)
    throw InputError("--jpeg-quality: must be in [10, 100]");
  if (o.tls_cert.empty() != o.tls_key.empty())
    throw InputError("--tls-cert and --tls-key: give both (or neither, for plain HTTP)");
  if (!o.tls_key.empty()) require_private_file(o.tls_key, "--tls-key");
  if (o.max_connections < 1 || o.max_connections > 4096)
    throw InputError("--max-connections: must be in [1, 4096]");
  if (o.max_viewers < 1 || o.max_viewers > 256)
    throw InputError("--max-viewers: must be in [1, 256]");
  check_tracker(o.tracker);
  check_hardware(o.hardware, o.tracker);
  if (o.hardware.real() && o.speed != 1.0)
    throw InputError("--speed: a robot over its link runs in real time (leave --speed out)");
  if (o.collect_first < 0 || o.collect_first > 100000)
    throw InputError("--collect-first: must be in [0, 100000]");
  if (o.hardware.real() && o.collect_first > 0)
    throw InputError(
        "--collect-first: collects on the simulated table; with --robot, collect "
        "from the page or with pushbench collect --robot");
  const GivenToken given = o.no_token ? GivenToken{} : given_token(o);
  std::string token = o.no_token ? "" : given.token.empty() ? random_token() : given.token;
  if (!given.token.empty() &&
      (given.token.size() < 8 || given.token.size() > 256 ||
       given.token.find_first_not_of(
           "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~") !=
           std::string::npos))
    throw InputError(given.source + ": 8 to 256 characters of A-Z, a-z, 0-9, '-', '.', '_', '~'");
  if (token.empty() && !loopback(o.bind))
    throw InputError("--bind " + o.bind +
                     ": refusing to serve beyond this machine without a token (drop --no-token)");
  if (!loopback(o.bind) && o.tls_cert.empty())
    std::fprintf(stderr,
                 "serve: warning: --bind %s serves plain HTTP: the token travels in clear text, "
                 "and anyone who can sniff the network can take it and drive the robot\n",
                 o.bind.c_str());
  return token;
}

/// --collect-first: a strategy collected at full speed before serving beats an hour in real time.
void collect_first(const ServeOptions& o) {
  const Setup setup = load_setup(o.scene, o.object);
  const std::string file = o.strategy.empty()
                               ? (fs::path(o.strategies) / (setup.object.name + ".csv")).string()
                               : o.strategy;
  fs::create_directories(fs::path(file).parent_path().empty() ? fs::path(".")
                                                              : fs::path(file).parent_path());
  load_or_collect(setup.scene, setup.object, file, true, o.collect_first, o.seed);
}

serve::ServeConfig serve_config(const ServeOptions& o, const std::string& token) {
  serve::ServeConfig cfg;
  SessionOptions& so = cfg.session;
  so.scene = o.scene;
  so.object = o.object;
  so.start = o.start;
  so.strategy = o.strategy;
  so.strategy_dir = o.strategies;
  so.tracker_label = o.hardware.real() ? "camera, robot link" : o.tracker;
  so.seed = o.seed;
  so.speed = o.speed;
  so.sync = !o.no_sync;
  const std::string tracker = o.tracker;
  const HardwareFlags hardware = o.hardware;
  so.make_rig = [tracker, hardware](const SceneDef& scene, const ObjectDef& object,
                                    const StartPose& start, uint64_t seed) {
    // A robot: each reset or change of scene or object opens a new session on it (the old
    // plant's last words are then not obeyed), and the start is where the robot stands.
    if (hardware.real()) return make_hardware_rig(hardware, scene, object);
    return make_rig(tracker, scene, object, start, seed);
  };
  cfg.view.width = o.width;
  cfg.view.height = o.height;
  cfg.view.fps = o.fps;  // 0: the camera rate (the control rate), from the scene
  cfg.view.jpeg_quality = o.jpeg_quality;
  cfg.view.backend = backend_of(o.gl);
  cfg.view.panels = !o.no_panels;
  cfg.server.bind = o.bind;
  cfg.server.port = o.port;
  cfg.server.router.access.token = token;
  if (!o.web.empty()) cfg.server.router.files = serve::web_files(o.web);
  cfg.server.allow_hosts = o.allow_hosts;
  cfg.server.max_viewers = o.max_viewers;
  cfg.server.max_connections = o.max_connections;
  cfg.server.tls_cert = o.tls_cert;
  cfg.server.tls_key = o.tls_key;
  return cfg;
}

int run_serve(const ServeOptions& o) {
  const std::string token = checked_token(o);
  const serve::StopSignals signals;  // before any thread starts
  if (o.collect_first > 0) collect_first(o);
  spdlog::info("seed {}", o.seed);
  serve::ServeConfig config = serve_config(o, token);
  config.on_failure = serve::StopSignals::waker();
  serve::ServeApp app(config);
  app.start();
  const SessionState st = app.session().state();
  std::printf(
      "pushbench serve: '%s' on scene '%s', %s tracker, %gx real time, strategy %s (%d samples)\n",
      st.object.c_str(), st.scene.c_str(),
      o.hardware.real() ? ("robot " + o.hardware.robot + ", camera").c_str() : o.tracker.c_str(),
      o.speed, st.strategy_path.c_str(), st.samples);
  std::printf("open %s\n", app.url().c_str());
  std::printf("stop with Ctrl-C (the robot stops first, the strategy file is finished)\n");
  std::fflush(stdout);
  const int sig = signals.wait(app);
  if (const auto why = app.failure()) {
    app.stop();
    std::fprintf(stderr, "pushbench serve: stopped, %s; the robot was told to stop\n",
                 why->c_str());
    return kJobFailed;
  }
  spdlog::info("{}: stopping the robot", sig == SIGINT ? "SIGINT" : "SIGTERM");
  app.stop();
  const SessionState end = app.session().state();
  spdlog::info("stopped: {} frames drawn; strategy {} has {} samples", app.workbench().frames(),
               end.strategy_path, end.samples);
  return kOk;
}

}  // namespace

void register_serve(CLI::App& app, Action& action) {
  auto o = std::make_shared<ServeOptions>();
  CLI::App* c = app.add_subcommand(
      "serve",
      "The operator's workbench: a live view of the table in a browser page, goals set by "
      "clicking, collection and delivery as jobs, controlled over HTTP (and the ImGui panels in "
      "the view).");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, false);
  add_start_option(c, o->start);
  c->add_option("--strategy", o->strategy,
                "Strategy CSV (default: STRATEGIES/OBJECT.csv); collections append to it");
  c->add_option("--strategies", o->strategies, "Directory of strategies, one per object")
      ->capture_default_str();
  c->add_option("--tracker", o->tracker,
                "truth | camera (AprilTag on simulated ceiling-camera frames)")
      ->capture_default_str();
  add_hardware_options(c, o->hardware);
  c->add_option("--bind", o->bind, "Address to listen on (0.0.0.0: every interface; needs a token)")
      ->capture_default_str();
  c->add_option("--port", o->port, "TCP port (0 = any free port)")->capture_default_str();
  c->add_option("--token", o->token,
                "Access token (default: $PUSHBENCH_TOKEN, else a random one, printed in the URL); "
                "other users of the machine see it in ps: prefer --token-file or PUSHBENCH_TOKEN");
  c->add_option("--token-file", o->token_file,
                "File whose first line is the access token (mode 600: one that others can read "
                "is refused)");
  c->add_flag("--no-token", o->no_token, "No access token (only with a loopback --bind)");
  c->add_option("--allow-host", o->allow_hosts, "A further Host name clients may use (repeatable)");
  c->add_option("--speed", o->speed, "Simulated seconds per wall second")->capture_default_str();
  add_seed_option(c, o->seed, "Random seed");
  c->add_option("--width", o->width, "Streamed view width (px)")->capture_default_str();
  c->add_option("--height", o->height, "Streamed view height (px)")->capture_default_str();
  c->add_option("--fps", o->fps, "Frames per second of the view (0 = the scene camera's rate)")
      ->capture_default_str();
  c->add_option("--jpeg-quality", o->jpeg_quality, "JPEG quality of streamed frames")
      ->capture_default_str();
  c->add_option("--tls-cert", o->tls_cert,
                "PEM certificate (chain) to serve HTTPS with, for a server beyond this machine: "
                "the token then never travels in clear text");
  c->add_option("--tls-key", o->tls_key,
                "PEM private key of --tls-cert (a file only you may read)");
  c->add_option("--max-connections", o->max_connections,
                "Connections at once, viewers included; the next is answered 503 and closed")
      ->capture_default_str();
  c->add_option("--max-viewers", o->max_viewers, "Streams (WebSocket + MJPEG) at once")
      ->capture_default_str();
  c->add_option("--gl", o->gl, "osmesa | egl (default: $PUSHBENCH_GL or osmesa)");
  c->add_option("--web", o->web, "Directory of the page (default: the assets' web/)");
  c->add_flag("--no-sync", o->no_sync, "Do not fsync after each collected sample");
  c->add_flag("--no-panels", o->no_panels, "No ImGui panels in the view");
  c->add_option("--collect-first", o->collect_first,
                "When the strategy is missing, not valid or has fewer initial samples, collect "
                "this many first (with the evaluation, at full speed)");
  c->callback([o, &action] { action = [o] { return run_serve(*o); }; });
}

}  // namespace pushbench::app
