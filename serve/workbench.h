// The render thread of `pushbench serve`: at the camera rate it draws the session's view with
// the ImGui panels on top, encodes it once as JPEG for every viewer, and turns what the operator
// clicked on a panel into the same commands the page sends. Mouse input from the page is queued
// and applied one button change per frame (ImGui 1.86 has no input queue: a press and release
// between two frames would be lost).
#pragma once

#include <atomic>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "draw/image.h"
#include "engine/session/session.h"
#include "render/gl/backend.h"
#include "render/view/workbench_view.h"
#include "server/net/frame_hub.h"
#include "server/router/router.h"

namespace pushbench::render {
class Rasterizer;
class Panels;
struct UiInput;
}  // namespace pushbench::render

namespace pushbench::serve {

struct WorkbenchOptions {
  int width = 1280, height = 720;  // px of the streamed view
  double fps = 30.0;               // frames per wall second (ServeApp: 0 = the camera rate)
  int jpeg_quality = 80;
  render::GlBackend backend = render::GlBackend::kOsMesa;
  std::vector<std::string> objects, scenes;  // for the pickers
  bool panels = true;
  int nice = 5;  // the render thread yields to the control loop
};

class Workbench {
 public:
  Workbench(Session& session, server::FrameHub& hub, WorkbenchOptions options);
  ~Workbench();
  /// Starts the render thread (opens the GL context in it; throws RenderError if it cannot).
  /// `on_failure` is told, from the render thread, what ended it if an exception does.
  void start(std::function<void(const std::string&)> on_failure = {});
  void stop();
  server::ViewGeometry geometry() const;
  /// The latest frame as PNG, encoded on demand (once per frame).
  std::shared_ptr<const std::string> png();
  /// Mouse state from the page (px of the view; buttons: 1 left, 2 right, 4 middle).
  void ui_input(double x, double y, int buttons, double wheel);
  long frames() const { return frames_.load(); }

 private:
  void loop();
  /// The page's pointer for this frame: queued moves up to the next button change.
  render::UiInput next_input();
  /// Draws the session's view (and the panels), publishes it as JPEG; what the operator clicked.
  std::vector<Command> draw_frame(render::Rasterizer& raster, render::Panels& panels,
                                  draw::Image& frame);
  render::ViewStyle style() const;  // of the streamed view, panels included
  struct Input {
    float x, y;
    int buttons;
    float wheel;
  };
  Session& session_;
  server::FrameHub& hub_;
  WorkbenchOptions opt_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<long> frames_{0};
  std::promise<void> started_;

  mutable std::mutex mu_;
  server::ViewGeometry geometry_;
  std::shared_ptr<const draw::Image> image_;
  long image_seq_ = 0, png_seq_ = -1;
  std::shared_ptr<const std::string> png_;
  std::deque<Input> input_;
  Input current_{-1, -1, 0, 0};
};

}  // namespace pushbench::serve
