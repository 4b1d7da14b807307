#include "engine/scene/scene_def.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/limits.h"
#include "engine/scene/assets.h"
#include "engine/scene/json_reader.h"

namespace pushbench {

long SceneDef::physics_rate() const { return std::lround(1.0 / time_step); }

int SceneDef::substeps() const {
  return std::max(1, static_cast<int>(std::lround(1.0 / (camera.fps * time_step))));
}

const StartPose& SceneDef::start_named(const std::string& n) const {
  if (n.empty() || n == "default") return start;
  auto it = starts.find(n);
  if (it != starts.end()) return it->second;
  std::string known = "default";
  for (const auto& [k, v] : starts) known += ", " + k;
  throw InputError("scene '" + name + "' has no start '" + n + "' (known: " + known + ")");
}

namespace {
using detail::IntField;
using detail::NumberField;
// Each field once: JSON key, member, and the range the simulation can run. A range bounds more
// than sense: Box2D's floats, the run time of a job (a robot at 1e-9 m/s never arrives) and the
// memory of a camera frame are limits too.
const std::vector<NumberField<RobotDef>> kRobot = {
    {"radius", &RobotDef::radius, 0.01, 0.5, false, "m"},
    {"mass", &RobotDef::mass, 0.1, 1000.0, false, "kg"},
    {"max_speed", &RobotDef::max_speed, 0.001, 2.0, false, "m/s"},
    {"fine_speed", &RobotDef::fine_speed, 0.0005, 2.0, false, "m/s"},
    {"max_turn_rate", &RobotDef::max_turn_rate, 0.01, 20.0, false, "rad/s"},
    {"fine_turn_rate", &RobotDef::fine_turn_rate, 0.005, 20.0, false, "rad/s"},
    {"actuation_noise", &RobotDef::actuation_noise, 0.0, 0.5, false, "(relative sigma)"},
    {"position_tolerance", &RobotDef::position_tolerance, 0.0, 0.05, true, "m"},
    {"angle_tolerance", &RobotDef::angle_tolerance, 0.0, 0.5, true, "rad"},
    {"marker_size", &RobotDef::marker_size, 0.0, 0.5, true, "m"},
};
const std::vector<IntField<RobotDef>> kRobotInts = {{"marker_id", &RobotDef::marker_id, 0, 32767}};
const std::vector<NumberField<CameraDef>> kCamera = {
    {"fps", &CameraDef::fps, 1.0, 240.0, false, "Hz"},
    {"height", &CameraDef::height_m, 0.1, 20.0, false, "m"},
    {"fov_deg", &CameraDef::fov_deg, 2.0, 170.0, false, "deg"},
    {"latency", &CameraDef::latency, 0.0, 1.0, false, "s"},
    {"noise", &CameraDef::noise, 0.0, 64.0, false, "grey levels"},
    {"blur", &CameraDef::blur, 0.0, 5.0, false, "px"},
    {"vignetting", &CameraDef::vignetting, 0.0, 0.95, false, "(fraction)"},
    {"k1", &CameraDef::k1, -0.5, 0.5, false, ""},
    {"k2", &CameraDef::k2, -0.5, 0.5, false, ""},
};
const std::vector<NumberField<TrackingDef>> kTracking = {
    {"position_noise", &TrackingDef::position_noise, 0.0, 0.05, false, "m"},
    {"heading_noise", &TrackingDef::heading_noise, 0.0, 0.5, false, "rad"},
    {"latency", &TrackingDef::latency, 0.0, 1.0, false, "s"},
    {"deadman_after", &TrackingDef::deadman_after, 0.0, 10.0, true, "s"},  // and >= 1/fps
    {"give_up_after", &TrackingDef::give_up_after, 0.0, 3600.0, true, "s"},
};
const std::vector<IntField<TrackingDef>> kTrackingInts = {
    {"noise_stream", &TrackingDef::noise_stream, 0, 1000000000}};
const std::vector<NumberField<SceneDef>> kPhysics = {
    {"time_step", &SceneDef::time_step, 1e-4, 0.02, false, "s"}};
const std::vector<IntField<SceneDef>> kGoalInts = {
    {"marker_id", &SceneDef::goal_marker_id, 0, 32767}};
constexpr int kMinPixels = 32, kMaxPixels = 4096;  // camera side (px): a frame stays < 100 MB
constexpr double kMinTable = kMinTableSide, kMaxTable = kMaxTableSide;  // m
constexpr size_t kMaxObstacles = 256, kMaxObstacleVertices = 256;
}  // namespace

namespace {
/// The camera, the tracking and the physics step: each in range, and the camera period a whole
/// number of physics steps.
void validate_sensing(const SceneDef& d, const std::string& file, std::vector<Problem>& ps) {
  auto bad = [&](const std::string& f, const std::string& why) { ps.push_back({file, f, why}); };
  const auto& c = d.camera;
  detail::check_fields(c, kCamera, {}, file, "camera.", ps);
  if (c.width < kMinPixels || c.width > kMaxPixels || c.height < kMinPixels ||
      c.height > kMaxPixels)
    bad("camera.resolution", "each side must be in [" + std::to_string(kMinPixels) + ", " +
                                 std::to_string(kMaxPixels) + "] px, got " +
                                 std::to_string(c.width) + "x" + std::to_string(c.height));
  if (c.family != "tag36h11" && c.family != "tag25h9" && c.family != "tagStandard41h12" &&
      c.family != "tag36h10")
    bad("camera.family", c.family == "tag16h5"
                             ? "tag16h5 is refused: its false-positive rate is high"
                             : "must be tag36h11, tag36h10, tag25h9 or tagStandard41h12");
  const auto& t = d.tracking;
  detail::check_fields(t, kTracking, kTrackingInts, file, "tracking.", ps);
  // Below one camera period every frame would trip it.
  if (c.fps > 0.0 && t.deadman_after < 1.0 / c.fps - 1e-9)
    bad("tracking.deadman_after", "must be at least one camera period (1/fps)");
  detail::check_fields(d, kPhysics, {}, file, "physics.", ps);
  if (d.time_step >= 1e-4 && d.time_step <= 0.02 && c.fps > 0.0) {
    const double ratio = 1.0 / (c.fps * d.time_step);
    if (std::abs(ratio - std::round(ratio)) > 1e-6 || ratio < 0.5)
      bad("physics.time_step", "camera period (1/fps) must be a whole number of physics steps");
  }
}

/// The goal, the obstacles and the starts: on the table, the obstacles simple polygons listed
/// counter-clockwise, no goal or start inside one.
void validate_layout(const SceneDef& d, const std::string& file, std::vector<Problem>& ps) {
  auto bad = [&](const std::string& f, const std::string& why) { ps.push_back({file, f, why}); };
  if (!d.on_table(d.goal)) bad("goal.at", "goal lies outside the table");
  if (d.obstacles.size() > kMaxObstacles)
    bad("obstacles", "at most " + std::to_string(kMaxObstacles) + " obstacles");
  for (size_t i = 0; i < d.obstacles.size() && i < kMaxObstacles; ++i) {
    const auto& o = d.obstacles[i];
    const std::string f = "obstacles[" + std::to_string(i) + "]";
    if (o.size() < 3 || o.size() > kMaxObstacleVertices)
      bad(f, "needs 3 to " + std::to_string(kMaxObstacleVertices) + " vertices");
    else if (!is_simple(o))
      bad(f, "self-intersecting or repeated vertices");
    else if (signed_area(o) < 0.0)
      bad(f, "vertices are clockwise; list them counter-clockwise");
    else if (std::any_of(o.begin(), o.end(), [&](Vec2 v) { return !d.on_table(v); }))
      bad(f, "reaches outside the table");
  }
  // A point inside an obstacle: the goal, an object start or a robot start (m, W).
  auto inside_obstacle = [&](Vec2 p, const std::string& f) {
    for (size_t i = 0; i < d.obstacles.size() && i < kMaxObstacles; ++i)
      if (d.obstacles[i].size() >= 3 && contains(d.obstacles[i], p)) {
        char at[64];
        std::snprintf(at, sizeof at, "(%.3f, %.3f)", p.x, p.y);
        bad(f, std::string(at) + " lies inside obstacles[" + std::to_string(i) + "]");
        return;
      }
  };
  inside_obstacle(d.goal, "goal.at");
  auto check_start = [&](const StartPose& s, const std::string& f) {
    if (!d.on_table(s.object.p)) bad(f + ".object.at", "object start lies outside the table");
    if (!d.on_table(s.robot)) bad(f + ".robot", "robot start lies outside the table");
    inside_obstacle(s.object.p, f + ".object.at");
    inside_obstacle(s.robot, f + ".robot");
  };
  check_start(d.start, "start");
  for (const auto& [k, s] : d.starts) check_start(s, "starts." + k);
}
}  // namespace

std::vector<Problem> validate(const SceneDef& d, const std::string& file) {
  std::vector<Problem> ps;
  auto bad = [&](const std::string& f, const std::string& why) { ps.push_back({file, f, why}); };
  if (d.name.empty())
    bad("name", "must not be empty");
  else if (!is_plain_name(d.name))
    bad("name", "'" + d.name + "' is not a plain name (" + kPlainNameRule + ")");
  for (int i = 0; i < 2; ++i) {
    const double v = i == 0 ? d.table_size.x : d.table_size.y;
    if (!(v >= kMinTable && v <= kMaxTable))
      bad("table.size[" + std::to_string(i) + "]",
          detail::range_text(kMinTable, kMaxTable, false, "m", v));
  }
  const auto& r = d.robot;
  detail::check_fields(r, kRobot, kRobotInts, file, "robot.", ps);
  if (r.fine_speed > r.max_speed) bad("robot.fine_speed", "must not exceed robot.max_speed");
  if (r.fine_turn_rate > r.max_turn_rate)
    bad("robot.fine_turn_rate", "must not exceed robot.max_turn_rate");
  if (r.marker_size > std::sqrt(2.0) * r.radius)
    bad("robot.marker_size", "must fit on the robot (at most sqrt(2) x radius)");
  detail::check_fields(d, {}, kGoalInts, file, "goal.", ps);
  if (d.goal_marker_id == r.marker_id) bad("goal.marker_id", "must differ from robot.marker_id");
  validate_sensing(d, file, ps);
  validate_layout(d, file, ps);
  return ps;
}

namespace {
StartPose read_start(detail::JsonReader r, bool required) {
  StartPose s;
  if (!r.is_object()) return s;
  r.allow_only({"object", "robot", "robot_heading"});
  if (required || r.has("object")) {
    if (!r.has("object")) r.problem(r.field("object"), "missing required field");
    auto o = r.child("object");
    o.allow_only({"at", "angle"});
    s.object = {o.vec2("at", {}, true), o.number("angle", 0.0)};
  }
  s.robot = r.vec2("robot", {}, true);
  s.robot_heading = r.number("robot_heading", s.robot_heading);
  return s;
}
}  // namespace

SceneDef parse_scene(const std::string& text, const std::string& file) {
  std::vector<Problem> ps;
  const auto j = detail::JsonReader::parse(text, file, ps);
  if (!ps.empty()) throw InputError(ps);
  detail::JsonReader r(j, file, ps);
  if (!r.is_object()) throw InputError(ps);
  r.allow_only({"name", "description", "table", "robot", "camera", "tracking", "goal", "obstacles",
                "start", "starts", "physics"});
  SceneDef d;
  d.name = r.string("name", "", true);
  auto table = r.child("table");
  table.allow_only({"size"});
  d.table_size = table.vec2("size", d.table_size);
  auto rb = r.child("robot");
  detail::read_fields(rb, d.robot, kRobot, kRobotInts);
  auto cam = r.child("camera");
  detail::read_fields(cam, d.camera, kCamera, {}, {"resolution", "family"});
  const Vec2 res = cam.vec2("resolution", {double(d.camera.width), double(d.camera.height)});
  if (res.x != std::floor(res.x) || res.y != std::floor(res.y)) {
    r.problem("camera.resolution", "must be whole pixels");
  } else {
    // Clamped so that an absurd size stays an int; validate() names the allowed range.
    d.camera.width = static_cast<int>(std::clamp(res.x, -1.0, 1e9));
    d.camera.height = static_cast<int>(std::clamp(res.y, -1.0, 1e9));
  }
  d.camera.family = cam.string("family", d.camera.family);
  auto tr = r.child("tracking");
  detail::read_fields(tr, d.tracking, kTracking, kTrackingInts);
  auto goal = r.child("goal");
  detail::read_fields(goal, d, {}, kGoalInts, {"at"});
  d.goal = goal.vec2("at", d.goal);
  if (r.has("obstacles")) {
    const auto& arr = j.at("obstacles");
    if (!arr.is_array()) {
      r.problem("obstacles", "expected an array of polygons");
    } else {
      for (size_t i = 0; i < arr.size(); ++i)
        d.obstacles.push_back(
            detail::read_polygon(arr[i], "obstacles[" + std::to_string(i) + "]", r));
    }
  }
  if (!r.has("start")) r.problem("start", "missing required field");
  d.start = read_start(r.child("start"), true);
  for (auto& [name, sr] : r.members("starts")) d.starts[name] = read_start(sr, true);
  auto ph = r.child("physics");
  detail::read_fields(ph, d, kPhysics, {});
  if (!ps.empty()) throw InputError(ps);
  ps = validate(d, file);
  if (!ps.empty()) throw InputError(ps);
  return d;
}

SceneDef load_scene(const std::string& path) { return parse_scene(read_text_file(path), path); }

namespace {
template <class S>
nlohmann::json fields_json(const S& s, const std::vector<NumberField<S>>& numbers,
                           const std::vector<IntField<S>>& ints) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : numbers) j[f.key] = s.*(f.member);
  for (const auto& f : ints) j[f.key] = s.*(f.member);
  return j;
}

nlohmann::json point_json(Vec2 p) { return nlohmann::json::array({p.x, p.y}); }

nlohmann::json start_json(const StartPose& s) {
  nlohmann::json j = {{"object", {{"at", point_json(s.object.p)}, {"angle", s.object.theta}}},
                      {"robot", point_json(s.robot)}};
  if (std::isfinite(s.robot_heading)) j["robot_heading"] = s.robot_heading;
  return j;
}
}  // namespace

std::string scene_json_text(const SceneDef& d, const std::string& description) {
  nlohmann::json j;
  j["name"] = d.name;
  j["description"] = description;
  j["table"] = {{"size", point_json(d.table_size)}};
  j["robot"] = fields_json(d.robot, kRobot, kRobotInts);
  nlohmann::json cam = fields_json(d.camera, kCamera, {});
  cam["resolution"] = nlohmann::json::array({d.camera.width, d.camera.height});
  cam["family"] = d.camera.family;
  j["camera"] = cam;
  j["tracking"] = fields_json(d.tracking, kTracking, kTrackingInts);
  nlohmann::json goal = fields_json(d, {}, kGoalInts);
  goal["at"] = point_json(d.goal);
  j["goal"] = goal;
  nlohmann::json obstacles = nlohmann::json::array();
  for (const Polygon& poly : d.obstacles) {
    nlohmann::json pj = nlohmann::json::array();
    for (Vec2 v : poly) pj.push_back(point_json(v));
    obstacles.push_back(pj);
  }
  j["obstacles"] = obstacles;
  j["start"] = start_json(d.start);
  nlohmann::json starts = nlohmann::json::object();
  for (const auto& [name, s] : d.starts) starts[name] = start_json(s);
  j["starts"] = starts;
  j["physics"] = fields_json(d, kPhysics, {});
  return j.dump(2) + "\n";
}

}  // namespace pushbench
