#include "serve/serve_app.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "engine/core/error.h"
#include "engine/scene/assets.h"

namespace pushbench::serve {

namespace fs = std::filesystem;

std::vector<std::string> asset_names(const std::string& kind) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(asset_dir()) / kind, ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::map<std::string, std::string> web_files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const char* name : {"index.html", "app.js", "style.css"}) {
    const fs::path p = fs::path(dir) / name;
    if (!fs::is_regular_file(p))
      throw InputError(p.string() + ": the page's file is missing (--web DIR)");
    files["/" + std::string(name)] = read_text_file(p.string());
  }
  files["/"] = files["/index.html"];
  return files;
}

/// What the router reaches: the session, the view's frames and geometry, the viewer count.
class ServeApp::Backend final : public pushbench::server::Backend {
 public:
  explicit Backend(ServeApp& a) : a_(a) {}
  Reply submit(Command c) override {
    if (const auto why = a_.failure())
      return {Reply::Code::kShutdown, "the engine has stopped: " + *why, "", 0};
    std::future<Reply> f = a_.session_->post(std::move(c));
    // The engine answers within a tick; one that does not is reported, never waited for forever.
    if (f.wait_for(std::chrono::seconds(10)) != std::future_status::ready)
      return {Reply::Code::kShutdown, "the engine did not answer within 10 s", "", 0};
    return f.get();
  }
  SessionState state() override { return a_.session_->state(); }
  std::vector<SessionEvent> events_since(long seq) override {
    return a_.session_->events_since(seq);
  }
  std::shared_ptr<const PushStrategy> strategy() override { return a_.session_->strategy(); }
  server::ViewGeometry geometry() override { return a_.workbench_->geometry(); }
  std::shared_ptr<const std::string> frame_jpeg() override { return a_.hub_.latest().jpeg; }
  std::shared_ptr<const std::string> frame_png() override { return a_.workbench_->png(); }
  void ui_input(double x, double y, int buttons, double wheel) override {
    a_.workbench_->ui_input(x, y, buttons, wheel);
  }
  std::vector<std::string> objects() override { return a_.cfg_.view.objects; }
  std::vector<std::string> scenes() override { return a_.cfg_.view.scenes; }
  int viewers() override { return a_.server_ ? a_.server_->viewers() : 0; }

 private:
  ServeApp& a_;
};

ServeApp::ServeApp(ServeConfig config) : cfg_(std::move(config)) {
  if (cfg_.view.objects.empty()) cfg_.view.objects = asset_names("objects");
  if (cfg_.view.scenes.empty()) cfg_.view.scenes = asset_names("scenes");
  if (cfg_.server.router.files.empty())
    cfg_.server.router.files = web_files((fs::path(asset_dir()) / "web").string());
  session_ = std::make_unique<Session>(cfg_.session);
  if (!(cfg_.view.fps > 0)) cfg_.view.fps = 1.0 / session_->state().period;  // the camera rate
  workbench_ = std::make_unique<Workbench>(*session_, hub_, cfg_.view);
  backend_ = std::make_unique<Backend>(*this);
  server_ = std::make_unique<server::Server>(cfg_.server, *backend_, hub_);
}

ServeApp::~ServeApp() { stop(); }

int ServeApp::start() {
  port_ = server_->start();
  started_ = true;
  const int nice = cfg_.engine_nice;
  engine_ = std::thread([this, nice] {
    // Best effort: a lower nice value needs privileges, and the loop works without them.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice);
    const auto why = escaped([this] { session_->run(); });
    if (!why) return;
    // The engine thread owns the robot: it stops it before anything else.
    const bool stopped = session_->stop_robot();
    spdlog::error("engine: {}; the robot {}", *why,
                  stopped ? "was told to stop" : "could not be told to stop");
    fail("engine: " + *why);
  });
  workbench_->start([this](const std::string& why) {
    session_->shutdown();  // the engine stops the robot as it leaves its loop
    fail("render: " + why);
  });
  io_ = std::thread([this] {
    const auto why = escaped([this] { server_->run(); });
    if (!why) return;
    session_->shutdown();  // the engine stops the robot as it leaves its loop
    fail("I/O: " + *why);
  });
  return port_;
}

std::optional<std::string> ServeApp::failure() const {
  std::lock_guard lk(failure_mu_);
  return failure_;
}

void ServeApp::fail(const std::string& why) {
  {
    std::lock_guard lk(failure_mu_);
    if (failure_) return;
    failure_ = why;
  }
  server_->stop();  // no more requests to an engine that is gone
  if (cfg_.on_failure) cfg_.on_failure(why);
}

void ServeApp::stop() {
  if (!started_ || stopped_) return;
  stopped_ = true;
  session_->shutdown();  // the robot stops and the strategy file is finished first
  if (engine_.joinable()) engine_.join();
  workbench_->stop();
  server_->stop();
  if (io_.joinable()) io_.join();
}

std::string ServeApp::url() const {
  const std::string& b = cfg_.server.bind;
  const std::string host = b == "0.0.0.0" || b == "::"        ? "127.0.0.1"
                           : b.find(':') != std::string::npos ? "[" + b + "]"
                                                              : b;
  const std::string& token = cfg_.server.router.access.token;
  return std::string(cfg_.server.tls_cert.empty() ? "http://" : "https://") + host + ":" +
         std::to_string(port_) + "/" + (token.empty() ? "" : "?token=" + token);
}

}  // namespace pushbench::serve
