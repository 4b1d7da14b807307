#include "app/cli.h"

#include <cmath>

#include "engine/core/error.h"

namespace pushbench::app {

Vec2 parse_vec2(const std::string& text, const std::string& flag) {
  const auto comma = text.find(',');
  if (comma != std::string::npos) {
    try {
      size_t n1 = 0, n2 = 0;
      const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
      const double x = std::stod(a, &n1), y = std::stod(b, &n2);
      if (n1 == a.size() && n2 == b.size() && std::isfinite(x) && std::isfinite(y)) return {x, y};
    } catch (const std::exception&) {
    }
  }
  throw InputError(flag + ": expected two numbers 'x,y' in metres, got '" + text + "'");
}

nlohmann::json pose_json(const Pose2& X) {
  return {{"x", X.p.x}, {"y", X.p.y}, {"theta", X.theta}};
}

}  // namespace pushbench::app
