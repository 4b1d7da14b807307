#include "engine/fidelity/pushes.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "engine/sim/world.h"

namespace pushbench {

namespace {
std::string fmt(const char* f, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

/// Where the ray from `from` along `dir` leaves the outline, and the inward normal there.
bool ray_exit(const Polygon& poly, Vec2 from, Vec2 dir, Vec2* at, Vec2* inward) {
  double best = 1e9;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()], e = b - a;
    const double den = cross(dir, e);
    if (std::abs(den) < 1e-12) continue;
    const double t = cross(a - from, e) / den, s = cross(a - from, dir) / den;
    if (t > 1e-9 && s >= 0.0 && s <= 1.0 && t < best) {
      best = t;
      *at = from + dir * t;
      *inward = normalized(Vec2{-e.y, e.x});  // CCW outline: the left of an edge is inside
    }
  }
  return best < 1e9;
}

/// The grid's pressure points and centre of mass, density from the object's mass regions.
std::vector<PressurePoint> pressure_grid(const ObjectDef& o, Vec2* com) {
  Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
  for (Vec2 q : o.outline) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  }
  const double h = 0.002;  // m
  std::vector<PressurePoint> out;
  Vec2 sum;
  double total = 0.0;
  for (double x = lo.x + h / 2; x < hi.x; x += h)
    for (double y = lo.y + h / 2; y < hi.y; y += h)
      if (contains(o.outline, {x, y})) {
        const double w = o.density_factor({x, y});
        out.push_back({{x, y}, w});
        sum += Vec2{x, y} * w;
        total += w;
      }
  *com = sum * (1.0 / total);
  return out;
}

Vec2 nearest_on_outline(const Polygon& poly, Vec2 q) {
  Vec2 best = poly.front();
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], e = poly[(i + 1) % poly.size()] - a;
    const Vec2 p = a + e * std::clamp(dot(q - a, e) / dot(e, e), 0.0, 1.0);
    if (norm(p - q) < norm(best - q)) best = p;
  }
  return best;
}

/// Where a disk of radius `r` moving from `from` along `dir` first touches the outline, and the
/// object's inward normal there (an edge's, or from the disk's centre to a vertex).
bool first_contact(const Polygon& poly, Vec2 from, Vec2 dir, double r, Vec2* at, Vec2* inward) {
  double best = 1e9;
  for (double s = 0.0; s < 0.5; s += 0.0002) {  // 0.2 mm steps: fine enough for the table
    const Vec2 c = from + dir * s;
    const Vec2 p = nearest_on_outline(poly, c);
    if (norm(p - c) <= r) {
      best = s;
      *at = p;
      *inward = normalized(p - c);
      break;
    }
  }
  return best < 1e9;
}

/// Can a disk of radius `r` at `c` stand clear of the outline?
bool disk_clear(const Polygon& poly, Vec2 c, double r) {
  if (contains(poly, c)) return false;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], e = poly[(i + 1) % poly.size()] - a;
    const double t = std::clamp(dot(c - a, e) / dot(e, e), 0.0, 1.0);
    if (norm(c - (a + e * t)) < r) return false;
  }
  return true;
}
}  // namespace

std::vector<CanonicalPush> canonical_pushes(const std::vector<ObjectDef>& objects,
                                            double robot_radius) {
  std::vector<CanonicalPush> out;
  for (const ObjectDef& o : objects) {
    Vec2 com;
    pressure_grid(o, &com);
    if (o.name == "box") {
      // Its short side is the face at x = -a/2 (the outline's leftmost edge).
      double left = 1e9;
      for (Vec2 q : o.outline) left = std::min(left, q.x);
      for (double y : {-0.04, -0.02, 0.0, 0.02, 0.04})
        for (double deg : {0.0, 15.0, 30.0, 45.0})
          out.push_back({fmt("box y=%+.0fcm %.0fdeg", y * 100, deg),
                         o.name,
                         {left, y},
                         {1, 0},
                         deg2rad(deg)});
    } else if (o.name == "disk") {
      for (double y : {0.0, 0.03}) {
        double r = 0.0;
        for (Vec2 q : o.outline) r = std::max(r, norm(q - com));
        const Vec2 c{com.x - std::sqrt(std::max(0.0, r * r - y * y)), com.y + y};
        // Pushed along +x (the push's direction against the normal at an off-centre point).
        const Vec2 n = normalized(com - c);
        char name[32];
        std::snprintf(name, sizeof name, "disk y=%+.0fcm", y * 100);
        out.push_back({name, o.name, c, n, -std::atan2(n.y, n.x)});
      }
    } else {
      const char* sides[] = {"from -x", "from -y", "from +x", "from +y"};
      for (int k = 0; k < 4; ++k) {
        const Vec2 dir = unit(k * 0.5 * kPi);  // the push's direction
        Vec2 at, n;
        if (!ray_exit(o.outline, com, -dir, &at, &n)) continue;
        // Pushed along `dir`, so against the normal by the angle between them.
        const double a = wrap_angle(std::atan2(dir.y, dir.x) - std::atan2(n.y, n.x));
        if (std::abs(a) > 1.2) continue;  // a face that cannot be pushed that way
        // A concave outline where the pusher would stand on another part of it: left out.
        if (!disk_clear(o.outline, at - n * robot_radius - dir * 0.005, robot_radius - 1e-4))
          continue;
        out.push_back({o.name + " " + sides[k], o.name, at, n, a});
      }
    }
  }
  return out;
}

const ObjectDef& object_of(const std::vector<ObjectDef>& objects, const CanonicalPush& push) {
  for (const ObjectDef& o : objects)
    if (o.name == push.object) return o;
  throw std::logic_error("no object '" + push.object + "' for the push '" + push.name + "'");
}

PointPush analytic_push(const ObjectDef& object, const CanonicalPush& push, double robot_radius) {
  PointPush P;
  P.support = pressure_grid(object, &P.com);
  // Where the round pusher, started as simulate_push starts it, first touches the outline.
  const Vec2 dir = rotate(push.normal, push.angle);
  P.contact = push.contact;
  P.normal = push.normal;
  first_contact(object.outline, push.contact - push.normal * robot_radius - dir * 0.005, dir,
                robot_radius, &P.contact, &P.normal);
  P.mu_contact = object.contact_friction;
  return P;
}

PushRun simulate_push(const SceneDef& scene_in, const ObjectDef& object, const CanonicalPush& push,
                      double speed, double distance) {
  SceneDef scene = scene_in;
  scene.tracking.position_noise = scene.tracking.heading_noise = 0.0;
  scene.robot.actuation_noise = 0.0;
  const Vec2 dir = rotate(push.normal, push.angle);
  const double R = scene.robot.radius;
  StartPose st;
  st.object = {{0.0, 0.0}, 0.0};
  // The robot 5 mm back along the push from where a round pusher touches the face at the
  // contact, heading along the push.
  st.robot = push.contact - push.normal * R - dir * 0.005;
  st.robot_heading = std::atan2(dir.y, dir.x);
  World w(scene, object, st);
  const auto wall0 = std::chrono::steady_clock::now();
  w.set_robot_command(speed, 0.0);
  const double t_give_up = 5.0 + 0.05 / speed;
  while (!w.robot_touches_object() && w.time() < t_give_up) w.step();
  for (int i = 0; i < 6; ++i) w.step();  // let the contact establish
  const Pose2 X0 = w.object_body_pose();
  const Vec2 r0 = w.robot_pose().p;
  PushRun out;
  const int every = std::max(1, static_cast<int>(std::lround(1.0 / (30.0 * w.time_step()))));
  long n = 0;
  const auto record = [&] {
    if (n++ % every != 0) return;
    out.object_path.push_back(w.object_body_pose());
    out.pusher_path.push_back(w.robot_pose().p);
  };
  record();
  // Slip: the tangential speed of the pusher's surface against the object's at the touching
  // point (the outline's point nearest the pusher's centre), integrated over the push.
  double slid = 0.0;
  Vec2 prev = r0;
  while (norm(w.robot_pose().p - r0) < distance && w.time() < t_give_up + 2 * distance / speed) {
    w.step();
    record();
    const Vec2 rc = w.robot_pose().p;
    const Vec2 v_robot = (rc - prev) * (1.0 / w.time_step());
    prev = rc;
    const Pose2 X = w.object_body_pose();
    const Vec2 c = nearest_on_outline(transformed(object.outline, X), rc);
    const Vec2 n = normalized(c - rc);
    const Vec2 t{-n.y, n.x};
    const Vec2 v_obj = w.object_velocity() + cross(w.object_angular_velocity(), c - w.object_com());
    slid += dot(v_robot - v_obj, t) * w.time_step();
  }
  const Pose2 X1 = w.object_body_pose();
  const double travel = norm(w.robot_pose().p - r0);
  out.rotation_per_metre = travel > 0 ? wrap_angle(X1.theta - X0.theta) / travel : 0.0;
  out.slip = travel > 0 ? slid / travel : 0.0;
  w.set_robot_command(0.0, 0.0);
  const Vec2 at_stop = w.object_com();
  for (int i = 0; i < static_cast<int>(1.0 / w.time_step()); ++i) {
    w.step();
    record();
  }
  out.drift = norm(w.object_com() - at_stop);
  out.sim_time = w.time();
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace pushbench
