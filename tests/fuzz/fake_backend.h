// The fuzz targets' backend of the command socket: it accepts everything and holds a little
// state, without an engine, and aborts on what the router must never hand it.
#pragma once

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "server/router/router.h"

namespace pushbench::fuzz {

using namespace pushbench::server;

/// A backend that accepts everything and holds a little state, without an engine.
struct FakeBackend final : Backend {
  Reply submit(Command c) override {
    if (c.kind == Command::Kind::kDeliver && !std::isfinite(c.goal.x))
      std::abort();  // must never get here
    Reply r;
    r.job = c.kind == Command::Kind::kStop ? 0 : 1;
    if (c.kind == Command::Kind::kDeliver && std::abs(c.goal.x) > 0.9)
      r = {Reply::Code::kUnprocessable, "off", "goal", 0};
    return r;
  }
  SessionState state() override {
    SessionState s;
    s.object = "L-shape";
    JobResult r;
    r.job = 1, r.kind = "deliver", r.outcome = "success", r.time = 12.5, r.pushes = 4;
    r.final_error = 0.01, r.goal = {0.1, 0.2}, r.goal_heading = 0.0;
    s.results.push_back(r);
    return s;
  }
  std::vector<SessionEvent> events_since(long seq) override {
    return {{seq + 1, 1.0, "info", "text \xff", 1}};
  }
  std::shared_ptr<const PushStrategy> strategy() override {
    return std::make_shared<PushStrategy>();
  }
  ViewGeometry geometry() override {
    return {1280, 720, 500.0, 490.0, 340.0, "[{\"id\":\"panel\"}]"};
  }
  std::shared_ptr<const std::string> frame_jpeg() override {
    return std::make_shared<std::string>("\xff\xd8jpeg");
  }
  std::shared_ptr<const std::string> frame_png() override { return nullptr; }
  void ui_input(double x, double y, int buttons, double) override {
    if (!std::isfinite(x) || !std::isfinite(y) || buttons < 0 || buttons > 7) std::abort();
  }
  std::vector<std::string> objects() override { return {"L-shape", "disk"}; }
  std::vector<std::string> scenes() override { return {"default"}; }
  int viewers() override { return 0; }
};

}  // namespace pushbench::fuzz
