#include "serve/workbench.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "media/image_io.h"
#include "render/gl/raster.h"
#include "render/view/panels.h"
#include "render/view/workbench_view.h"

namespace pushbench::serve {

namespace {

render::PanelModel panel_model(const SessionState& s, const WorkbenchOptions& o) {
  render::PanelModel m;
  m.job = s.job;
  m.job_id = s.job_id;
  m.phase = s.phase;
  m.progress = s.progress;
  m.object = s.object;
  m.scene = s.scene;
  m.tracker = s.tracker;
  m.objects = o.objects;
  m.scenes = o.scenes;
  m.k = s.k;
  m.kw = s.kw;
  m.offset = s.offset;
  m.speed = s.speed;
  m.samples = s.samples;
  m.initial = s.initial;
  m.collect_target = s.collect_target;
  m.queries = s.queries;
  m.in_a_row = s.in_a_row;
  m.curve = s.success_curve;
  m.robot_fresh = s.tracking.robot_fresh;
  m.object_fresh = s.tracking.object_fresh;
  m.robot_age = s.tracking.robot_age;
  m.object_age = s.tracking.object_age;
  m.rejections = s.tracking.rejections;
  m.deadman_stops = s.tracking.deadman_stops;
  m.sim_time = s.sim_time;
  m.deadline_misses = s.deadline_misses;
  m.has_goal = s.has_goal;
  m.goal_x = s.goal.x;
  m.goal_y = s.goal.y;
  m.has_goal_heading = s.goal_heading.has_value();
  m.goal_heading = rad2deg(s.goal_heading.value_or(0.0));
  return m;
}

/// A panel action as the command the page's button would send.
Command to_command(const render::PanelAction& a, const SessionState& s) {
  Command c;
  c.source = "panel";
  if (a.command == "collect" || a.command == "evaluate") {
    c.kind = Command::Kind::kCollect;
    c.samples = std::max(400, s.initial);
    c.evaluate = a.command == "evaluate";
  } else if (a.command == "deliver") {
    c.kind = Command::Kind::kDeliver;
    c.goal = s.has_goal ? s.goal : s.default_goal;
    if (s.has_goal) c.goal_heading = s.goal_heading;
  } else if (a.command == "reset") {
    c.kind = Command::Kind::kReset;
  } else if (a.command == "object" || a.command == "scene") {
    c.kind = a.command == "object" ? Command::Kind::kObject : Command::Kind::kScene;
    c.name = a.name;
  } else if (a.command == "params") {
    c.kind = Command::Kind::kParams;
    if (a.k > 0) c.k = a.k;
    if (a.kw > 0) c.kw = a.kw;
    if (a.offset >= 0) c.offset = a.offset;
    if (a.speed > 0) c.speed = a.speed;
  } else {
    c.kind = Command::Kind::kStop;
  }
  return c;
}

}  // namespace

Workbench::Workbench(Session& session, server::FrameHub& hub, WorkbenchOptions options)
    : session_(session), hub_(hub), opt_(std::move(options)) {
  const render::WorldToPx m = render::workbench_transform(session_.state().table_size, style());
  geometry_ = {opt_.width, opt_.height, m.scale, m.cx, m.cy, "[]"};
}

Workbench::~Workbench() { stop(); }

render::ViewStyle Workbench::style() const {
  render::ViewStyle st;
  st.width = opt_.width;
  st.height = opt_.height;
  st.ui = opt_.height / 720.0;
  st.panel_width = opt_.panels ? static_cast<int>(render::Panels::kWidth * st.ui) : 0;
  return st;
}

void Workbench::start() {
  std::future<void> ok = started_.get_future();
  thread_ = std::thread([this] { loop(); });
  ok.get();  // rethrows a GL context that could not be opened
}

void Workbench::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

server::ViewGeometry Workbench::geometry() const {
  std::lock_guard lk(mu_);
  return geometry_;
}

std::shared_ptr<const std::string> Workbench::png() {
  std::shared_ptr<const draw::Image> img;
  long seq;
  {
    std::lock_guard lk(mu_);
    if (png_seq_ == image_seq_ && png_) return png_;
    img = image_;
    seq = image_seq_;
  }
  if (!img) return nullptr;
  auto png = std::make_shared<const std::string>(media::encode_png(*img));
  std::lock_guard lk(mu_);
  png_ = png;
  png_seq_ = seq;
  return png;
}

void Workbench::ui_input(double x, double y, int buttons, double wheel) {
  std::lock_guard lk(mu_);
  if (input_.size() >= 256) input_.pop_front();  // a page flooding moves loses the oldest
  input_.push_back(
      {static_cast<float>(x), static_cast<float>(y), buttons, static_cast<float>(wheel)});
}

void Workbench::loop() {
  std::unique_ptr<render::Rasterizer> raster;
  try {
    raster = std::make_unique<render::Rasterizer>(opt_.backend);
  } catch (...) {
    started_.set_exception(std::current_exception());
    return;
  }
  // The control loop comes first: drawing for viewers may lag, steering the robot may not.
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), opt_.nice);
  started_.set_value();
  render::Panels panels;
  draw::Image frame;
  std::vector<std::future<Reply>> pending;
  using Clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / opt_.fps));
  auto next = Clock::now();
  while (!stop_) {
    next += period;
    const SessionState st = session_.state();
    const SceneView view = session_.view();
    const render::ViewStyle style = this->style();
    const draw::Canvas canvas = render::draw_workbench(view, style);
    // One button change per frame: a press and its release land in two frames.
    render::UiInput in;
    {
      std::lock_guard lk(mu_);
      current_.wheel = 0;
      while (!input_.empty()) {
        const Input next_in = input_.front();
        const bool change = next_in.buttons != current_.buttons;
        current_ = next_in;
        input_.pop_front();
        if (change) break;
      }
      in.x = current_.x;
      in.y = current_.y;
      for (int b = 0; b < 3; ++b) in.down[b] = (current_.buttons >> b) & 1;
      in.wheel = current_.wheel;
    }
    std::vector<render::PanelAction> actions;
    std::vector<render::PanelRect> rects;
    const render::PanelModel model = panel_model(st, opt_);
    try {
      if (opt_.panels)
        raster->draw(canvas, frame, in, [&] {
          actions = panels.build(model, opt_.width, opt_.height, style.ui, &rects);
        });
      else
        raster->draw(canvas, frame);
      auto jpeg = std::make_shared<const std::string>(media::encode_jpeg(frame, opt_.jpeg_quality));
      nlohmann::json pj = nlohmann::json::array();
      for (const auto& r : rects)
        pj.push_back({{"id", r.id}, {"x", r.x}, {"y", r.y}, {"w", r.w}, {"h", r.h}});
      const render::WorldToPx m = render::workbench_transform(view.table_size, style);
      {
        std::lock_guard lk(mu_);
        geometry_ = {opt_.width, opt_.height, m.scale, m.cx, m.cy, pj.dump()};
        image_ = std::make_shared<const draw::Image>(frame);
        ++image_seq_;
      }
      hub_.publish(std::move(jpeg));
      ++frames_;
    } catch (const std::exception& e) {
      spdlog::error("render thread: {}", e.what());
    }
    for (const auto& a : actions) pending.push_back(session_.post(to_command(a, st)));
    // Panel commands the engine refused are shown in the job log, where the operator looks.
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
        ++it;
        continue;
      }
      const Reply r = it->get();
      if (!r.ok()) session_.note("error", "panel: " + r.error);
      it = pending.erase(it);
    }
    const auto now = Clock::now();
    if (now > next + period) next = now;  // behind: skip frames instead of rushing
    std::this_thread::sleep_until(next);
  }
}

}  // namespace pushbench::serve
