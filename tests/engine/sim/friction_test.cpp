// Ground friction from support points, checked against closed forms through the dynamics.
#include <gtest/gtest.h>

#include "engine/sim/world.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

constexpr double kG = 9.81;

/// Resisting force (N) and torque (N m) measured from the change of the twist over a few steps
/// with no contact: F = m dv/dt, T = I dw/dt.
struct Resistance {
  double force, torque;
};
Resistance measure(World& w, Vec2 v0, double w0, int steps = 6) {
  w.set_object_velocity(v0, w0);
  const Vec2 v_start = w.object_velocity();
  const double w_start = w.object_angular_velocity();
  for (int i = 0; i < steps; ++i) w.step();
  const double dt = steps * w.time_step();
  return {w.footprint().mass * norm(w.object_velocity() - v_start) / dt,
          w.object_inertia() * std::abs(w.object_angular_velocity() - w_start) / dt};
}

/// Mean distance from the centre of an a x b rectangle (closed form).
double rectangle_mean_radius(double a, double b) {
  const double d = std::hypot(a, b);
  return (2 * d + a * a / b * std::log((b + d) / a) + b * b / a * std::log((a + d) / b)) / 12.0;
}

TEST(GroundFriction, TranslationIsResistedByMuMG) {
  const SceneDef s = test::quiet_scene();
  for (const char* name : {"disk", "box", "L-shape", "scissors"}) {
    const ObjectDef o = test::object(name);
    World w(s, o, s.start);
    const double expected = o.ground_friction * o.mass * kG;
    for (Vec2 dir : {Vec2{1, 0}, Vec2{0.6, -0.8}}) {
      const Resistance r = measure(w, dir * 0.3, 0.0);
      EXPECT_NEAR(r.force, expected, 0.05 * expected) << name;
    }
  }
}

TEST(GroundFriction, RotationTorqueMatchesClosedFormIntegral) {
  const SceneDef s = test::quiet_scene();
  {
    const ObjectDef disk = test::object("disk");
    const double R = norm(disk.outline[0]);
    World w(s, disk, s.start);
    const double expected = 2.0 / 3.0 * disk.ground_friction * disk.mass * kG * R;
    const double got = measure(w, {}, 6.0).torque;
    std::printf("disk friction torque: simulated %.5f, closed form %.5f N m\n", got, expected);
    EXPECT_NEAR(got, expected, 0.05 * expected);
  }
  {
    const ObjectDef box = test::object("box");
    World w(s, box, s.start);
    const double expected = box.ground_friction * box.mass * kG * rectangle_mean_radius(0.20, 0.10);
    const double got = measure(w, {}, 6.0).torque;
    std::printf("box friction torque: simulated %.5f, closed form %.5f N m\n", got, expected);
    EXPECT_NEAR(got, expected, 0.05 * expected);
  }
}

TEST(GroundFriction, FrictionOnlyDissipates) {
  // A slow twist comes to rest without reversing or chattering: kinetic energy never grows.
  const SceneDef s = test::quiet_scene();
  World w(s, test::object("L-shape"), s.start);
  w.set_object_velocity({0.004, -0.002}, 0.05);
  auto energy = [&] {
    const Vec2 v = w.object_velocity();
    const double om = w.object_angular_velocity();
    return 0.5 * w.footprint().mass * dot(v, v) + 0.5 * w.object_inertia() * om * om;
  };
  double last = energy();
  for (int i = 0; i < 240; ++i) {
    w.step();
    EXPECT_LE(energy(), last * (1.0 + 1e-6) + 1e-18) << "step " << i;
    last = energy();
  }
  EXPECT_LT(norm(w.object_velocity()), 1e-9);
  EXPECT_LT(std::abs(w.object_angular_velocity()), 1e-8);
}

/// Rotation centre (body frame) of an object driven by a pure couple from rest.
Vec2 rotation_centre_under_couple(const ObjectDef& o) {
  const SceneDef s = test::quiet_scene();
  World w(s, o, s.start);
  const double torque = 1.6 * o.ground_friction * o.mass * kG * rectangle_mean_radius(0.20, 0.10);
  for (int i = 0; i < 120; ++i) {
    w.apply_object_torque(torque);
    w.step();
  }
  const Vec2 v = w.object_velocity();
  const double om = w.object_angular_velocity();
  const Vec2 c_W = w.object_com() + perp(v) / om;  // the point with zero velocity
  return w.object_body_pose().inverse_transform(c_W);
}

TEST(GroundFriction, HeavierRegionShiftsRotationCentreTowardIt) {
  ObjectDef uniform = test::object("box");
  ObjectDef heavy = uniform;
  heavy.mass_distribution.push_back({{0.07, 0.0}, 0.03, 5.0});
  const Vec2 cu = rotation_centre_under_couple(uniform);
  const Vec2 ch = rotation_centre_under_couple(heavy);
  EXPECT_NEAR(cu.x, 0.0, 0.002);
  EXPECT_NEAR(cu.y, 0.0, 0.002);
  EXPECT_GT(ch.x, 0.01);  // toward the heavy end at +x
  EXPECT_NEAR(ch.y, 0.0, 0.003);
}

TEST(Footprint, HasEnoughPointsAndConservesMass) {
  for (const auto& name : test::asset_names("objects")) {
    const ObjectDef o = test::object(name);
    const Footprint f = make_footprint(o);
    EXPECT_GE(f.points.size(), 64u) << name;
    double m = 0.0;
    for (const auto& p : f.points) m += p.mass;
    EXPECT_NEAR(m, o.mass, 1e-9) << name;
    EXPECT_NEAR(f.area, signed_area(o.outline), 0.01 * signed_area(o.outline)) << name;
  }
  const ObjectDef box = test::object("box");
  EXPECT_NEAR(make_footprint(box).inertia, box.mass * (0.04 + 0.01) / 12.0,
              1e-3 * box.mass * 0.05 / 12.0);
}

}  // namespace
}  // namespace pushbench
