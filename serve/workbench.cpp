#include "serve/workbench.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "media/image_io.h"
#include "render/gl/raster.h"
#include "render/view/panels.h"
#include "render/view/workbench_view.h"

namespace pushbench::serve {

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

void Workbench::start(std::function<void(const std::string&)> on_failure) {
  std::future<void> ok = started_.get_future();
  thread_ = std::thread([this, on_failure] {
    const auto why = escaped([this] { loop(); });
    if (!why) return;
    spdlog::error("render thread: {}", *why);
    if (on_failure) on_failure(*why);
  });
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

render::UiInput Workbench::next_input() {
  // One button change per frame: a press and its release land in two frames.
  render::UiInput in;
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
  return in;
}

std::vector<Command> Workbench::draw_frame(render::Rasterizer& raster, render::Panels& panels,
                                           draw::Image& frame) {
  const SessionState st = session_.state();
  const SceneView view = session_.view();
  const render::ViewStyle style = this->style();
  const draw::Canvas canvas = render::draw_workbench(view, style);
  const render::UiInput in = next_input();
  std::vector<Command> clicked;
  std::vector<render::PanelRect> rects;
  if (opt_.panels)
    raster.draw(canvas, frame, in, [&] {
      clicked =
          panels.build(st, {opt_.objects, opt_.scenes}, opt_.width, opt_.height, style.ui, &rects);
    });
  else
    raster.draw(canvas, frame);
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
  return clicked;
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
    std::vector<Command> clicked;
    try {
      clicked = draw_frame(*raster, panels, frame);
    } catch (const std::exception& e) {
      spdlog::error("render thread: {}", e.what());
    }
    for (Command& c : clicked) pending.push_back(session_.post(std::move(c)));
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
