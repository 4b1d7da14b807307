// Benchmark of `pushbench serve` as a user runs it (a separate process, 1280x720, real time, a
// learned delivery running): command round trips, frames per second to 1, 4 and 8 WebSocket
// viewers, the control loop's missed deadlines, and the server's CPU per viewer, all in one run.
//   serve_bench PUSHBENCH [SECONDS_PER_CASE]
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "engine/core/stats.h"
#include "tests/server/http_client.h"
#include "tests/server/ws_client.h"

namespace {

using namespace pushbench::test;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
const std::string kToken = "bench-token-123456";

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// CPU seconds (user + system) of a process, from /proc.
double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "?";
}

/// `pushbench serve` started as a child process, its port read from what it prints.
struct ServeProcess {
  pid_t pid = -1;
  int port = 0;
};
ServeProcess start_serve(const std::string& pb, const std::filesystem::path& dir) {
  int out[2];
  if (pipe(out) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], 1);
    close(out[0]);
    // Room for the attack case's 1,000 idle sockets and 16 slow viewers beside the measured ones.
    execl(pb.c_str(), pb.c_str(), "serve", "--object", "L-shape", "--strategies", dir.c_str(),
          "--port", "0", "--token", kToken.c_str(), "--no-sync", "--max-connections", "1200",
          "--max-viewers", "24", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  std::string printed;
  char buf[4096];
  while (true) {
    const ssize_t n = read(out[0], buf, sizeof buf);
    if (n <= 0) return {pid, 0};
    printed.append(buf, static_cast<size_t>(n));
    const size_t at = printed.find("open http://127.0.0.1:");
    if (at != std::string::npos && printed.find('/', at + 22) != std::string::npos)
      return {pid, std::stoi(printed.substr(at + 22))};
  }
}

json state_of(int port) {
  return json::parse(http_request(port, "GET", "/api/state", "", {}, kToken).body, nullptr, false);
}

/// Frames per second to 0, 1, 4 and 8 WebSocket viewers over `window` s each, with the server's
/// CPU and the control loop's missed deadlines, as a Markdown table on stdout.
void viewer_table(const ServeProcess& serve, double window) {
  std::printf(
      "| viewers | fps per viewer (min / mean) | server CPU (%% of a core) | CPU per viewer | "
      "missed deadlines / ticks |\n"
      "|---|---|---|---|---|\n");
  double cpu0 = 0;
  for (int viewers : {0, 1, 4, 8}) {
    std::vector<std::unique_ptr<WsViewer>> vs;
    for (int i = 0; i < viewers; ++i) vs.push_back(std::make_unique<WsViewer>(serve.port, kToken));
    for (auto& v : vs)
      while (!v->connected && !v->done) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // settle
    std::vector<long> f0;
    for (auto& v : vs) f0.push_back(v->frames);
    const json s0 = state_of(serve.port);
    const double c0 = cpu_seconds(serve.pid);
    const auto t0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(window));
    const double wall = seconds_since(t0);
    const double cpu = (cpu_seconds(serve.pid) - c0) / wall;
    const json s1 = state_of(serve.port);
    double fmin = 1e9, fsum = 0;
    for (size_t i = 0; i < vs.size(); ++i) {
      const double fps = (vs[i]->frames - f0[i]) / wall;
      fmin = std::min(fmin, fps);
      fsum += fps;
    }
    if (viewers == 0) cpu0 = cpu;
    const long misses =
        s1["engine"]["deadline_misses"].get<long>() - s0["engine"]["deadline_misses"].get<long>();
    const long ticks = s1["ticks"].get<long>() - s0["ticks"].get<long>();
    char fps[64] = "-", per[32] = "-";
    if (viewers) {
      std::snprintf(fps, sizeof fps, "%.1f / %.1f", fmin, fsum / viewers);
      std::snprintf(per, sizeof per, "%.1f %%", 100.0 * (cpu - cpu0) / viewers);
    }
    std::printf("| %d | %s | %.0f %% | %s | %ld / %ld |\n", viewers, fps, 100.0 * cpu, per, misses,
                ticks);
    std::fflush(stdout);
  }
}

/// Round trips with 4 viewers watching: POST /api/stop is answered after the robot's command was
/// set to zero, so its round trip bounds the time from the POST to the robot's command changing.
void round_trips(int port) {
  std::vector<std::unique_ptr<WsViewer>> vs;
  for (int i = 0; i < 4; ++i) vs.push_back(std::make_unique<WsViewer>(port, kToken));
  std::vector<double> stop_rt, goal_rt, state_rt;
  for (int i = 0; i < 200; ++i) {
    auto t = Clock::now();
    const Resp g =
        http_request(port, "POST", "/api/goal",
                     i % 2 ? R"({"x": -0.5, "y": 0.3})" : R"({"x": 0.5, "y": -0.3})", {}, kToken);
    if (g.status == 202) goal_rt.push_back(seconds_since(t));
    while (state_of(port)["job"]["name"] != "deliver")
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    t = Clock::now();
    if (http_request(port, "POST", "/api/stop", "", {}, kToken).status == 200)
      stop_rt.push_back(seconds_since(t));
    t = Clock::now();
    state_of(port);
    state_rt.push_back(seconds_since(t));
    while (state_of(port)["job"]["name"] != "idle")
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::printf("\n| round trip (4 viewers) | n | p50 | p99 |\n|---|---|---|---|\n");
  std::printf("| POST /api/stop (robot command set to zero) | %zu | %.2f ms | %.2f ms |\n",
              stop_rt.size(), 1e3 * pushbench::quantile(stop_rt, 0.5),
              1e3 * pushbench::quantile(stop_rt, 0.99));
  std::printf("| POST /api/goal (delivery accepted) | %zu | %.2f ms | %.2f ms |\n", goal_rt.size(),
              1e3 * pushbench::quantile(goal_rt, 0.5), 1e3 * pushbench::quantile(goal_rt, 0.99));
  std::printf("| GET /api/state | %zu | %.2f ms | %.2f ms |\n", state_rt.size(),
              1e3 * pushbench::quantile(state_rt, 0.5), 1e3 * pushbench::quantile(state_rt, 0.99));
}

/// GET /api/state round trips and one viewer's frames per second, with nothing else connected
/// and then beside 1,000 idle sockets, 16 viewers that never read and 32 clients uploading 16
/// MiB strategies without a token, over and over; the control loop's missed deadlines in each.
void attack_table(const ServeProcess& serve) {
  const int port = serve.port;
  std::printf(
      "\n| connected besides | GET /api/state p50 | p99 | one viewer's fps | missed deadlines "
      "/ ticks |\n|---|---|---|---|---|\n");
  const auto measure = [port](const std::string& label) {
    WsViewer v(port, kToken);
    while (!v.connected && !v.done) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // settle
    const long f0 = v.frames;
    const json s0 = state_of(port);
    const auto t0 = Clock::now();
    std::vector<double> rt;
    for (int i = 0; i < 300; ++i) {
      const auto t = Clock::now();
      if (http_request(port, "GET", "/api/state", "", {}, kToken).status == 200)
        rt.push_back(seconds_since(t));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const double wall = seconds_since(t0);
    const json s1 = state_of(port);
    std::printf(
        "| %s | %.2f ms (%zu of 300 answered) | %.2f ms | %.1f | %ld / %ld |\n", label.c_str(),
        1e3 * pushbench::quantile(rt, 0.5), rt.size(), 1e3 * pushbench::quantile(rt, 0.99),
        (v.frames - f0) / wall,
        s1["engine"]["deadline_misses"].get<long>() - s0["engine"]["deadline_misses"].get<long>(),
        s1["ticks"].get<long>() - s0["ticks"].get<long>());
    std::fflush(stdout);
  };
  measure("nothing");
  // The server's CPU with 1,100 idle sockets held, against none, over 4 s each (the render
  // thread's frames are most of both).
  const auto cpu_over = [&](double window) {
    const double c0 = cpu_seconds(serve.pid);
    const auto t0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(window));
    return (cpu_seconds(serve.pid) - c0) / seconds_since(t0);
  };
  const double cpu_none = cpu_over(4.0);
  std::vector<int> idle;
  for (int i = 0; i < 1100; ++i)
    if (const int fd = connect_to(port); fd >= 0) idle.push_back(fd);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // accepted
  const double cpu_idle = cpu_over(4.0);
  for (int fd : idle) ::close(fd);
  idle.clear();
  measure("nothing, just after 1,100 idle sockets went");
  std::printf(
      "\nserver CPU: %.0f %% of a core with nothing connected, %.0f %% with 1,100 idle "
      "sockets held\n\n| connected besides | GET /api/state p50 | p99 | one viewer's fps | "
      "missed deadlines / ticks |\n|---|---|---|---|---|\n",
      100 * cpu_none, 100 * cpu_idle);
  for (int i = 0; i < 1000; ++i)
    if (const int fd = connect_to(port); fd >= 0) idle.push_back(fd);
  std::vector<std::unique_ptr<WsViewer>> slow;
  for (int i = 0; i < 16; ++i) slow.push_back(std::make_unique<WsViewer>(port, kToken, false));
  std::atomic<bool> stop{false};
  std::vector<std::thread> uploaders;
  const std::string body(16u << 20, 'x');
  for (int i = 0; i < 32; ++i)
    uploaders.emplace_back([&] {
      const std::string head =
          "PUT /api/strategy HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
          "\r\nContent-Length: 16777216\r\n\r\n";
      while (!stop) {
        const int fd = connect_to(port);
        if (fd < 0) continue;
        ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
        for (size_t at = 0; at < body.size() && !stop;) {
          const ssize_t n = ::send(fd, body.data() + at, body.size() - at, MSG_NOSIGNAL);
          if (n <= 0) break;
          at += static_cast<size_t>(n);
        }
        ::close(fd);
      }
    });
  measure(std::to_string(idle.size()) +
          " idle sockets, 16 viewers that never read, 32 clients uploading 16 MiB without a token");
  stop = true;
  for (auto& t : uploaders) t.join();
  for (int fd : idle) ::close(fd);
  for (auto& v : slow) v->stop = true;
  slow.clear();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: serve_bench PUSHBENCH [SECONDS_PER_CASE]\n");
    return 2;
  }
  const std::string pb = argv[1];
  const double window = argc > 2 ? std::stod(argv[2]) : 6.0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("pushbench-serve-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string strategy = (dir / "L-shape.csv").string();
  const std::string collect =
      pb + " collect --object L-shape --samples 400 --evaluate --no-sync --out " + strategy +
      " >/dev/null 2>&1";
  if (std::system(collect.c_str()) != 0) return 1;
  const ServeProcess serve = start_serve(pb, dir);
  if (!serve.port) return 1;
  while (http_request(serve.port, "GET", "/api/frame.jpg", "", {}, kToken).status != 200)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));

  // Keeps a learned delivery running between two far goals.
  std::atomic<bool> stop_keeper{false};
  std::atomic<bool> paused{false};
  std::thread keeper([&] {
    int g = 0;
    while (!stop_keeper) {
      if (!paused) {
        const json st = state_of(serve.port);
        if (st.is_object() && st["job"]["name"] == "idle") {
          const char* goal = g++ % 2 ? R"({"x": -0.55, "y": -0.4})" : R"({"x": 0.55, "y": 0.4})";
          http_request(serve.port, "POST", "/api/goal", goal, {}, kToken);
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  std::printf(
      "# pushbench serve benchmark\n\nmachine: %u cores, %s; view 1280x720 at 30 fps, JPEG q80, "
      "real time, truth tracker, learned deliveries of the L-shape running; %.0f s per case\n\n",
      std::thread::hardware_concurrency(), cpu_model().c_str(), window);
  viewer_table(serve, window);
  attack_table(serve);
  paused = true;
  round_trips(serve.port);
  const json end = state_of(serve.port);
  std::printf("\nmissed deadlines over the whole run: %ld of %ld ticks (max lateness %.1f ms)\n",
              end["engine"]["deadline_misses"].get<long>(), end["ticks"].get<long>(),
              1e3 * end["engine"]["max_lateness"].get<double>());
  stop_keeper = true;
  keeper.join();
  kill(serve.pid, SIGINT);
  int status = 0;
  waitpid(serve.pid, &status, 0);
  std::filesystem::remove_all(dir);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}
