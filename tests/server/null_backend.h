// A backend for the server's and the router's tests that answers every call with nothing; a test
// overrides the calls it is about.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "server/router/router.h"

namespace pushbench::test {

struct NullBackend : server::Backend {
  Reply submit(Command) override { return {}; }
  SessionState state() override { return {}; }
  std::vector<SessionEvent> events_since(long) override { return {}; }
  std::shared_ptr<const PushStrategy> strategy() override { return nullptr; }
  server::ViewGeometry geometry() override { return {}; }
  std::shared_ptr<const std::string> frame_jpeg() override { return nullptr; }
  std::shared_ptr<const std::string> frame_png() override { return nullptr; }
  void ui_input(double, double, int, double) override {}
  std::vector<std::string> objects() override { return {}; }
  std::vector<std::string> scenes() override { return {}; }
  int viewers() override { return 0; }
};

}  // namespace pushbench::test
