#include "engine/sim/world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>

#include "engine/sim/decompose.h"

namespace pushbench {

namespace {
// Box2D is tuned for bodies of 0.1-10 m and has a 1 cm polygon skin and 5 mm slop. Our objects
// are 10-35 cm and the robot 5 cm, so the simulation runs in decimetres: the skin becomes 1 mm.
constexpr double kScale = 10.0;  // Box2D length units per metre
constexpr uintptr_t kRobotTag = 1, kObjectTag = 2, kObstacleTag = 3;

b2Vec2 to_b2(Vec2 p) {
  return {static_cast<float>(p.x * kScale), static_cast<float>(p.y * kScale)};
}
Vec2 from_b2(const b2Vec2& p) { return {p.x / kScale, p.y / kScale}; }

/// Robot-object contacts use the asset's robot-object friction, whatever the mixing rule says.
class ContactFriction : public b2ContactListener {
 public:
  explicit ContactFriction(float mu_c) : mu_c_(mu_c) {}
  void PreSolve(b2Contact* c, const b2Manifold*) override {
    const auto a = c->GetFixtureA()->GetUserData().pointer;
    const auto b = c->GetFixtureB()->GetUserData().pointer;
    if ((a == kRobotTag && b == kObjectTag) || (a == kObjectTag && b == kRobotTag)) {
      c->SetFriction(mu_c_);
      c->SetRestitution(0.0f);
    }
  }

 private:
  float mu_c_;
};

void add_polygon_fixtures(b2Body* body, const Polygon& outline, float friction, uintptr_t tag) {
  for (const Polygon& piece : convex_decompose(outline, b2_maxPolygonVertices)) {
    b2Vec2 pts[b2_maxPolygonVertices];
    for (size_t i = 0; i < piece.size(); ++i) pts[i] = to_b2(piece[i]);
    b2PolygonShape shape;
    shape.Set(pts, static_cast<int32>(piece.size()));
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = 1.0f;  // overridden by SetMassData for the object
    fd.friction = friction;
    fd.restitution = 0.0f;
    fd.userData.pointer = tag;
    body->CreateFixture(&fd);
  }
}
}  // namespace

struct World::Impl {
  SceneDef scene;
  ObjectDef object;
  WorldOptions opt;
  Footprint footprint;
  b2World world{b2Vec2(0.0f, 0.0f)};
  ContactFriction listener;
  b2Body* robot = nullptr;
  b2Body* obj = nullptr;
  long steps = 0;
  long free_steps = 0;
  // How far (m) the robot may still drive before its gap to the object and the obstacles must
  // be measured again; negative: not known. Valid only while the object rests.
  double free_budget = -1.0;
  bool full_step = false;  // the next step must be a Box2D step (a torque is pending)
  double reach = 0.0;      // the support points' largest distance from the centre of mass (m)
  double cmd_v = 0.0, cmd_w = 0.0;  // noisy command in force (m/s, rad/s)
  Rng rng;
  // Support points relative to the centre of mass, body frame (m), as separate x and y arrays
  // so that the friction loop vectorises.
  std::vector<double> rx_B, ry_B;
  std::vector<double> mu_m_g;  // per point: mu_g m_i g (N)

  Impl(const SceneDef& s, const ObjectDef& o, const WorldOptions& w)
      : scene(s),
        object(o),
        opt(w),
        footprint(make_footprint(o, w.support_points)),
        listener(static_cast<float>(o.contact_friction)),
        rng(w.seed) {}

  void apply_ground_friction();
  bool object_in_contact() const;
  void bring_to_rest();
  double robot_gap() const;
  bool free_step();
  double inertia_com() const { return obj->GetInertia(); }
};

World::World(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
             const WorldOptions& options)
    : impl_(std::make_unique<Impl>(scene, object, options)) {
  Impl& m = *impl_;
  m.world.SetAllowSleeping(false);
  m.world.SetContinuousPhysics(false);  // push speeds are centimetres per second
  m.world.SetContactListener(&m.listener);

  // Object: one dynamic body, convex fixtures, mass properties from the footprint quadrature.
  b2BodyDef od;
  od.type = b2_dynamicBody;
  od.position = to_b2(start.object.p);
  od.angle = static_cast<float>(start.object.theta);
  m.obj = m.world.CreateBody(&od);
  add_polygon_fixtures(m.obj, object.outline, static_cast<float>(object.contact_friction),
                       kObjectTag);
  b2MassData md;
  md.mass = static_cast<float>(m.footprint.mass);
  md.center = to_b2(m.footprint.com_B);
  const double c2 = dot(m.footprint.com_B, m.footprint.com_B);
  // Box2D wants the inertia about the body origin, in its length units.
  md.I = static_cast<float>((m.footprint.inertia + m.footprint.mass * c2) * kScale * kScale);
  m.obj->SetMassData(&md);
  for (const auto& sp : m.footprint.points) {
    m.rx_B.push_back(sp.r_B.x - m.footprint.com_B.x);
    m.ry_B.push_back(sp.r_B.y - m.footprint.com_B.y);
    m.mu_m_g.push_back(object.ground_friction * sp.mass * options.gravity);
    m.reach = std::max(m.reach, std::hypot(m.rx_B.back(), m.ry_B.back()));
  }
  while (m.rx_B.size() % 4 != 0) {  // pad for the four-lane friction loop
    m.rx_B.push_back(0.0);
    m.ry_B.push_back(0.0);
    m.mu_m_g.push_back(0.0);
  }

  // Robot: a heavy dynamic disc whose twist is set every step (no side slip).
  const Pose2 X_WB = start.object;
  double heading = start.robot_heading;
  if (std::isnan(heading)) {
    const Vec2 d = X_WB.transform(m.footprint.com_B) - start.robot;
    heading = std::atan2(d.y, d.x);
  }
  b2BodyDef rd;
  rd.type = b2_dynamicBody;
  rd.position = to_b2(start.robot);
  rd.angle = static_cast<float>(heading);
  rd.fixedRotation = true;  // the wheels hold the heading: contacts cannot turn the robot
  m.robot = m.world.CreateBody(&rd);
  b2CircleShape circle;
  circle.m_radius = static_cast<float>(scene.robot.radius * kScale);
  b2FixtureDef fd;
  fd.shape = &circle;
  fd.density = 1.0f;
  fd.friction = 0.3f;
  fd.userData.pointer = kRobotTag;
  m.robot->CreateFixture(&fd);
  b2MassData rm;
  rm.mass = static_cast<float>(scene.robot.mass);
  rm.center = b2Vec2(0.0f, 0.0f);
  rm.I = static_cast<float>(0.5 * scene.robot.mass * std::pow(scene.robot.radius * kScale, 2));
  m.robot->SetMassData(&rm);

  b2BodyDef sd;
  b2Body* ground = m.world.CreateBody(&sd);
  for (const Polygon& obstacle : scene.obstacles)
    add_polygon_fixtures(ground, obstacle, 0.3f, kObstacleTag);

  // Overlap at the start would explode the contact solver: refuse it as bad input.
  if (const std::string why = start_problem(scene, object, start); !why.empty())
    throw InputError(why);
}

std::string start_problem(const SceneDef& scene, const ObjectDef& object, const StartPose& start) {
  const Polygon outline_W = transformed(object.outline, start.object);
  if (contains(outline_W, start.robot) ||
      boundary_distance(outline_W, start.robot) < scene.robot.radius)
    return "robot start (" + std::to_string(start.robot.x) + ", " + std::to_string(start.robot.y) +
           ") overlaps the object '" + object.name + "'";
  for (size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Polygon& ob = scene.obstacles[i];
    if (contains(ob, start.robot) || boundary_distance(ob, start.robot) < scene.robot.radius)
      return "robot start overlaps obstacle " + std::to_string(i);
  }
  return "";
}

World::~World() = default;

void World::set_robot_command(double v, double omega) {
  Impl& m = *impl_;
  const auto& r = m.scene.robot;
  v = std::clamp(v, -r.max_speed, r.max_speed);
  omega = std::clamp(omega, -r.max_turn_rate, r.max_turn_rate);
  if (r.actuation_noise > 0.0) {
    v *= 1.0 + m.rng.normal(r.actuation_noise);
    omega *= 1.0 + m.rng.normal(r.actuation_noise);
  }
  m.cmd_v = v;
  m.cmd_w = omega;
}

void World::Impl::apply_ground_friction() {
  // Dissipative impulse (docs/DESIGN.md section 4): sum each support point's Coulomb impulse for
  // the current twist, then apply the fraction of it that at most brings the twist to rest along
  // that impulse. Friction thus only dissipates and the object settles without chatter.
  const b2Vec2 vb = obj->GetLinearVelocity();
  const Vec2 v{vb.x / kScale, vb.y / kScale};
  const double w = obj->GetAngularVelocity();
  if (v.x == 0.0 && v.y == 0.0 && w == 0.0) return;
  const double dt = scene.time_step;
  const double c = std::cos(obj->GetAngle()), s = std::sin(obj->GetAngle());
  // Four independent partial sums (fixed order, so still deterministic) let the compiler use
  // SIMD lanes; a single running sum could not be reordered.
  constexpr size_t kLanes = 4;
  double jx_acc[kLanes] = {}, jy_acc[kLanes] = {}, ja_acc[kLanes] = {};
  const size_t n = rx_B.size();  // padded to a multiple of kLanes with zero-weight points
  for (size_t i = 0; i < n; i += kLanes) {
    for (size_t l = 0; l < kLanes; ++l) {
      const double rx = c * rx_B[i + l] - s * ry_B[i + l], ry = s * rx_B[i + l] + c * ry_B[i + l];
      const double ux = v.x - w * ry, uy = v.y + w * rx;
      const double un = std::sqrt(ux * ux + uy * uy);
      // A point at rest has no friction direction.
      const double k = un > 1e-12 ? -mu_m_g[i + l] * dt / un : 0.0;
      const double jx = k * ux, jy = k * uy;
      jx_acc[l] += jx;
      jy_acc[l] += jy;
      ja_acc[l] += rx * jy - ry * jx;
    }
  }
  const double Jx = (jx_acc[0] + jx_acc[1]) + (jx_acc[2] + jx_acc[3]);
  const double Jy = (jy_acc[0] + jy_acc[1]) + (jy_acc[2] + jy_acc[3]);
  const double Ja = (ja_acc[0] + ja_acc[1]) + (ja_acc[2] + ja_acc[3]);
  const Vec2 J{Jx, Jy};
  const double mass = footprint.mass;
  const double I = inertia_com() / (kScale * kScale);
  const double denom = dot(J, J) / mass + Ja * Ja / I;
  if (denom <= 0.0) return;
  const double scale = std::clamp(-(dot(v, J) + w * Ja) / denom, 0.0, 1.0);
  const Vec2 v1 = v + J * (scale / mass);
  const double w1 = w + Ja * scale / I;
  obj->SetLinearVelocity(to_b2(v1));
  obj->SetAngularVelocity(static_cast<float>(w1));
}

void World::step() {
  Impl& m = *impl_;
  const float a = m.robot->GetAngle();
  m.robot->SetLinearVelocity(b2Vec2(static_cast<float>(m.cmd_v * kScale) * std::cos(a),
                                    static_cast<float>(m.cmd_v * kScale) * std::sin(a)));
  m.robot->SetAngularVelocity(static_cast<float>(m.cmd_w));
  ++m.steps;
  if (m.opt.skip_free_steps && !m.full_step) {
    m.bring_to_rest();
    if (m.free_step()) return;
    m.free_budget = -1.0;
  }
  m.apply_ground_friction();
  m.world.Step(static_cast<float>(m.scene.time_step), m.opt.velocity_iterations,
               m.opt.position_iterations);
  m.full_step = false;
}

bool World::Impl::object_in_contact() const {
  for (const b2ContactEdge* e = obj->GetContactList(); e; e = e->next)
    if (e->contact->IsTouching()) return true;
  return false;
}

void World::Impl::bring_to_rest() {
  // Without a contact, friction stops an object whose fastest point moves at under kRest within
  // the step (mu g dt is about 1e-2 m/s); the dissipative impulse would leave a residue of order
  // 1e-13 m/s for ever, and a resting object is what lets the robot drive without Box2D.
  constexpr double kRest = 1e-4;  // m/s
  const b2Vec2 vb = obj->GetLinearVelocity();
  const float w = obj->GetAngularVelocity();
  if (vb.x == 0.0f && vb.y == 0.0f && w == 0.0f) return;
  const double speed = std::hypot(vb.x, vb.y) / kScale + std::abs(w) * reach;
  if (speed >= kRest || object_in_contact()) return;
  obj->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  obj->SetAngularVelocity(0.0f);
}

double World::Impl::robot_gap() const {
  // Box2D's polygons carry a skin of b2_polygonRadius: contacts start that far out.
  const Vec2 c = from_b2(robot->GetPosition());
  const double R = scene.robot.radius + b2_polygonRadius / kScale;
  const Pose2 X_WB{from_b2(obj->GetPosition()), obj->GetAngle()};
  const Vec2 c_B = X_WB.inverse_transform(c);
  double gap = contains(object.outline, c_B) ? 0.0 : boundary_distance(object.outline, c_B) - R;
  for (const Polygon& ob : scene.obstacles)
    gap = std::min(gap, contains(ob, c) ? 0.0 : boundary_distance(ob, c) - R);
  return gap;
}

bool World::Impl::free_step() {
  const b2Vec2 vo = obj->GetLinearVelocity();
  if (vo.x != 0.0f || vo.y != 0.0f || obj->GetAngularVelocity() != 0.0f) return false;
  // Box2D integrates a lone body as c += h v, a += h w in float; the same here, exactly.
  const float h = static_cast<float>(scene.time_step);
  const b2Vec2 v = robot->GetLinearVelocity();
  const float w = robot->GetAngularVelocity();
  const double travel = std::hypot(v.x, v.y) * h / kScale;
  constexpr double kMargin = 0.002;  // m kept clear besides the step's travel
  if (free_budget < travel) free_budget = robot_gap() - kMargin;
  if (free_budget < travel) return false;
  free_budget -= travel;
  b2Vec2 c = robot->GetWorldCenter();
  float a = robot->GetAngle();
  c += h * v;
  a += h * w;
  robot->SetTransform(c, a);
  ++free_steps;
  return true;
}

long World::steps() const { return impl_->steps; }
long World::free_steps() const { return impl_->free_steps; }
double World::time() const { return impl_->steps * impl_->scene.time_step; }
double World::time_step() const { return impl_->scene.time_step; }

Pose2 World::robot_pose() const {
  return {from_b2(impl_->robot->GetPosition()), wrap_angle(impl_->robot->GetAngle())};
}
Pose2 World::object_body_pose() const {
  return {from_b2(impl_->obj->GetPosition()), wrap_angle(impl_->obj->GetAngle())};
}
Pose2 World::object_marker_pose() const { return object_body_pose() * impl_->object.X_BO(); }
Vec2 World::object_com() const { return from_b2(impl_->obj->GetWorldCenter()); }
Vec2 World::object_velocity() const { return from_b2(impl_->obj->GetLinearVelocity()); }
double World::object_angular_velocity() const { return impl_->obj->GetAngularVelocity(); }

void World::set_object_velocity(Vec2 v_W, double w) {
  impl_->obj->SetLinearVelocity(to_b2(v_W));
  impl_->obj->SetAngularVelocity(static_cast<float>(w));
}
void World::apply_object_torque(double torque) {
  impl_->full_step = true;  // a torque acts in the next Box2D step: it must be taken
  impl_->obj->ApplyTorque(static_cast<float>(torque * kScale * kScale), true);
}
void World::teleport_robot(const Pose2& X) {
  impl_->robot->SetTransform(to_b2(X.p), static_cast<float>(X.theta));
  impl_->robot->SetLinearVelocity(b2Vec2(0, 0));
  impl_->robot->SetAngularVelocity(0);
  impl_->free_budget = -1.0;
}
void World::teleport_object(const Pose2& X) {
  impl_->obj->SetTransform(to_b2(X.p), static_cast<float>(X.theta));
  set_object_velocity({}, 0.0);
  impl_->free_budget = -1.0;
}

const SceneDef& World::scene() const { return impl_->scene; }
const ObjectDef& World::object() const { return impl_->object; }
const Footprint& World::footprint() const { return impl_->footprint; }
double World::object_inertia() const { return impl_->inertia_com() / (kScale * kScale); }

std::vector<Polygon> World::object_fixtures() const {
  std::vector<Polygon> out;
  for (const b2Fixture* f = impl_->obj->GetFixtureList(); f; f = f->GetNext()) {
    const auto* shape = static_cast<const b2PolygonShape*>(f->GetShape());
    Polygon p;
    for (int i = 0; i < shape->m_count; ++i) p.push_back(from_b2(shape->m_vertices[i]));
    out.push_back(std::move(p));
  }
  return out;
}

bool World::object_touches_obstacle() const {
  for (const b2ContactEdge* e = impl_->obj->GetContactList(); e; e = e->next) {
    if (!e->contact->IsTouching()) continue;
    b2Contact* c = e->contact;
    if (c->GetFixtureA()->GetUserData().pointer == kObstacleTag ||
        c->GetFixtureB()->GetUserData().pointer == kObstacleTag)
      return true;
  }
  return false;
}

bool World::robot_touches_object() const {
  for (const b2ContactEdge* e = impl_->robot->GetContactList(); e; e = e->next)
    if (e->other == impl_->obj && e->contact->IsTouching()) return true;
  return false;
}

}  // namespace pushbench
