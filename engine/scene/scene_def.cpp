#include "engine/scene/scene_def.h"

#include <cmath>

#include "engine/scene/assets.h"
#include "engine/scene/json_reader.h"

namespace pushbench {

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

std::vector<Problem> validate(const SceneDef& d, const std::string& file) {
  std::vector<Problem> ps;
  auto bad = [&](const std::string& f, const std::string& why) { ps.push_back({file, f, why}); };
  auto positive = [&](double v, const std::string& f, const char* unit) {
    if (!(v > 0.0)) bad(f, std::string("must be positive (") + unit + ")");
  };
  if (d.name.empty()) bad("name", "must not be empty");
  positive(d.table_size.x, "table.size[0]", "m");
  positive(d.table_size.y, "table.size[1]", "m");
  const auto& r = d.robot;
  if (!(r.radius > 0.0 && r.radius <= 0.5)) bad("robot.radius", "must be in (0, 0.5] m");
  positive(r.mass, "robot.mass", "kg");
  positive(r.max_speed, "robot.max_speed", "m/s");
  positive(r.fine_speed, "robot.fine_speed", "m/s");
  if (r.fine_speed > r.max_speed) bad("robot.fine_speed", "must not exceed robot.max_speed");
  positive(r.max_turn_rate, "robot.max_turn_rate", "rad/s");
  positive(r.fine_turn_rate, "robot.fine_turn_rate", "rad/s");
  if (r.fine_turn_rate > r.max_turn_rate)
    bad("robot.fine_turn_rate", "must not exceed robot.max_turn_rate");
  if (!(r.actuation_noise >= 0.0 && r.actuation_noise < 0.5))
    bad("robot.actuation_noise", "must be in [0, 0.5)");
  positive(r.position_tolerance, "robot.position_tolerance", "m");
  positive(r.angle_tolerance, "robot.angle_tolerance", "rad");
  if (r.marker_id < 0) bad("robot.marker_id", "must be a non-negative integer");
  positive(r.marker_size, "robot.marker_size", "m");
  if (r.marker_size > std::sqrt(2.0) * r.radius)
    bad("robot.marker_size", "must fit on the robot (at most sqrt(2) x radius)");
  if (d.goal_marker_id < 0) bad("goal.marker_id", "must be a non-negative integer");
  if (d.goal_marker_id == r.marker_id) bad("goal.marker_id", "must differ from robot.marker_id");
  const auto& c = d.camera;
  if (c.width <= 0 || c.height <= 0) bad("camera.resolution", "must be positive (px)");
  if (!(c.fps > 0.0 && c.fps <= 240.0)) bad("camera.fps", "must be in (0, 240] Hz");
  positive(c.height_m, "camera.height", "m");
  if (!(c.fov_deg > 1.0 && c.fov_deg < 170.0)) bad("camera.fov_deg", "must be in (1, 170) deg");
  if (!(c.latency >= 0.0 && c.latency <= 1.0)) bad("camera.latency", "must be in [0, 1] s");
  if (!(c.noise >= 0.0)) bad("camera.noise", "must be non-negative (grey levels)");
  if (!(c.blur >= 0.0 && c.blur <= 5.0)) bad("camera.blur", "must be in [0, 5] px");
  if (!(c.vignetting >= 0.0 && c.vignetting < 1.0)) bad("camera.vignetting", "must be in [0, 1)");
  if (!(std::abs(c.k1) < 0.5 && std::abs(c.k2) < 0.5))
    bad("camera.k1", "distortion must be within +-0.5");
  if (c.family != "tag36h11" && c.family != "tag25h9" && c.family != "tagStandard41h12" &&
      c.family != "tag36h10")
    bad("camera.family", c.family == "tag16h5"
                             ? "tag16h5 is refused: its false-positive rate is high"
                             : "must be tag36h11, tag36h10, tag25h9 or tagStandard41h12");
  const auto& t = d.tracking;
  if (!(t.position_noise >= 0.0)) bad("tracking.position_noise", "must be non-negative (m)");
  if (!(t.heading_noise >= 0.0)) bad("tracking.heading_noise", "must be non-negative (rad)");
  if (!(t.latency >= 0.0 && t.latency <= 1.0)) bad("tracking.latency", "must be in [0, 1] s");
  // Below one camera period every frame would trip it; NaN and infinities are refused too.
  if (!(t.deadman_after >= (c.fps > 0.0 ? 1.0 / c.fps : 0.0) - 1e-9 && t.deadman_after <= 10.0))
    bad("tracking.deadman_after", "must be in [1/fps, 10] s");
  if (!(t.give_up_after > 0.0 && t.give_up_after <= 3600.0))
    bad("tracking.give_up_after", "must be in (0, 3600] s");
  if (t.noise_stream < 0) bad("tracking.noise_stream", "must be a non-negative integer");
  if (!(d.time_step > 0.0 && d.time_step <= 0.02)) {
    bad("physics.time_step", "must be in (0, 0.02] s");
  } else if (c.fps > 0.0) {
    const double ratio = 1.0 / (c.fps * d.time_step);
    if (std::abs(ratio - std::round(ratio)) > 1e-6 || ratio < 0.5)
      bad("physics.time_step", "camera period (1/fps) must be a whole number of physics steps");
  }
  if (!d.on_table(d.goal)) bad("goal.at", "goal lies outside the table");
  for (size_t i = 0; i < d.obstacles.size(); ++i) {
    const auto& o = d.obstacles[i];
    const std::string f = "obstacles[" + std::to_string(i) + "]";
    if (o.size() < 3)
      bad(f, "needs at least 3 vertices");
    else if (!is_simple(o))
      bad(f, "self-intersecting or repeated vertices");
    else if (signed_area(o) < 0.0)
      bad(f, "vertices are clockwise; list them counter-clockwise");
  }
  auto check_start = [&](const StartPose& s, const std::string& f) {
    if (!d.on_table(s.object.p)) bad(f + ".object.at", "object start lies outside the table");
    if (!d.on_table(s.robot)) bad(f + ".robot", "robot start lies outside the table");
  };
  check_start(d.start, "start");
  for (const auto& [k, s] : d.starts) check_start(s, "starts." + k);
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
  rb.allow_only({"radius", "mass", "max_speed", "fine_speed", "max_turn_rate", "fine_turn_rate",
                 "actuation_noise", "position_tolerance", "angle_tolerance", "marker_id",
                 "marker_size"});
  auto& R = d.robot;
  R.radius = rb.number("radius", R.radius);
  R.mass = rb.number("mass", R.mass);
  R.max_speed = rb.number("max_speed", R.max_speed);
  R.fine_speed = rb.number("fine_speed", R.fine_speed);
  R.max_turn_rate = rb.number("max_turn_rate", R.max_turn_rate);
  R.fine_turn_rate = rb.number("fine_turn_rate", R.fine_turn_rate);
  R.actuation_noise = rb.number("actuation_noise", R.actuation_noise);
  R.position_tolerance = rb.number("position_tolerance", R.position_tolerance);
  R.angle_tolerance = rb.number("angle_tolerance", R.angle_tolerance);
  R.marker_id = rb.integer("marker_id", R.marker_id);
  R.marker_size = rb.number("marker_size", R.marker_size);
  auto cam = r.child("camera");
  cam.allow_only({"resolution", "fps", "height", "fov_deg", "latency", "noise", "blur",
                  "vignetting", "k1", "k2", "family"});
  const Vec2 res = cam.vec2("resolution", {double(d.camera.width), double(d.camera.height)});
  d.camera.width = static_cast<int>(res.x);
  d.camera.height = static_cast<int>(res.y);
  if (res.x != std::floor(res.x) || res.y != std::floor(res.y))
    r.problem("camera.resolution", "must be whole pixels");
  d.camera.fps = cam.number("fps", d.camera.fps);
  d.camera.height_m = cam.number("height", d.camera.height_m);
  d.camera.fov_deg = cam.number("fov_deg", d.camera.fov_deg);
  d.camera.latency = cam.number("latency", d.camera.latency);
  d.camera.noise = cam.number("noise", d.camera.noise);
  d.camera.blur = cam.number("blur", d.camera.blur);
  d.camera.vignetting = cam.number("vignetting", d.camera.vignetting);
  d.camera.k1 = cam.number("k1", d.camera.k1);
  d.camera.k2 = cam.number("k2", d.camera.k2);
  d.camera.family = cam.string("family", d.camera.family);
  auto tr = r.child("tracking");
  tr.allow_only({"position_noise", "heading_noise", "latency", "deadman_after", "give_up_after",
                 "noise_stream"});
  d.tracking.position_noise = tr.number("position_noise", d.tracking.position_noise);
  d.tracking.heading_noise = tr.number("heading_noise", d.tracking.heading_noise);
  d.tracking.latency = tr.number("latency", d.tracking.latency);
  d.tracking.deadman_after = tr.number("deadman_after", d.tracking.deadman_after);
  d.tracking.give_up_after = tr.number("give_up_after", d.tracking.give_up_after);
  d.tracking.noise_stream = tr.integer("noise_stream", d.tracking.noise_stream);
  auto goal = r.child("goal");
  goal.allow_only({"marker_id", "at"});
  d.goal_marker_id = goal.integer("marker_id", d.goal_marker_id);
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
  ph.allow_only({"time_step"});
  d.time_step = ph.number("time_step", d.time_step);
  if (!ps.empty()) throw InputError(ps);
  ps = validate(d, file);
  if (!ps.empty()) throw InputError(ps);
  return d;
}

SceneDef load_scene(const std::string& path) { return parse_scene(read_text_file(path), path); }

}  // namespace pushbench
