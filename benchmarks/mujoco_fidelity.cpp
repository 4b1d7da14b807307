// The canonical pushes of `pushbench fidelity` in MuJoCo 2.2, beside pushbench's own
// physics and the quasi-static oracle, in one run. A benchmark-only program: the engine never
// links MuJoCo. MuJoCo's side is reported, not asserted.
//
// The model, per push (settings also in docs/RESULTS.md), in two variants:
// - the object: a free body of one mesh geom per convex piece of pushbench's decomposition,
//   extruded 1 cm, its mass and inertia given explicitly from the footprint pushbench uses;
// - "meshes": the floor (a plane) touches the meshes; object-floor friction mu_g with torsional
//   friction on (condim 4), its coefficient mu_g times the object's mean support radius, so that
//   a spinning object meets about the friction moment the support points give;
// - "support spheres": the floor touches 1 mm spheres at pushbench's support points instead (its
//   pressure distribution as contact points), condim 3; the meshes are kept for the pusher;
// - the pusher: a cylinder of the robot's radius on two slide joints, 10 kg, its velocity set
//   every step (a mocap body is teleported and MuJoCo's friction would see it at rest);
//   object-pusher friction mu_c (a contact's friction is the larger geom's: the object carries 0);
// - options: timestep 1 ms, elliptic friction cones, impratio 10, Newton solver, noslip
//   iterations 10 (MuJoCo's advice against creeping contacts), default solref and solimp.
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/control/scenario.h"
#include "engine/core/atomic_file.h"
#include "engine/fidelity/check.h"
#include "engine/fidelity/paths.h"
#include "engine/sim/decompose.h"
#include "engine/sim/support.h"

using namespace pushbench;

namespace {

struct MjRun {
  double rotation_per_metre = 0.0, slip = 0.0, drift = 0.0, sim_time = 0.0, wall_time = 0.0;
  bool ok = false;
  // From first contact on, every 1/30 s: the object's body pose and the pusher's centre.
  std::vector<Pose2> object_path;
  std::vector<Vec2> pusher_path;
};

/// `supports`: the floor touches small spheres at pushbench's support points (its pressure
/// distribution) instead of the meshes' faces, the meshes kept for the pusher only.
std::string model_xml(const ObjectDef& o, const Footprint& fp, double R, Vec2 robot, double mu_g,
                      double mu_c, bool supports) {
  std::ostringstream x;
  x.precision(9);
  double mean_r = 0.0;
  for (const auto& p : fp.points) mean_r += p.mass * norm(p.r_B - fp.com_B);
  mean_r /= fp.mass;
  const double h = 0.01;
  x << "<mujoco model='push'>\n"
    << "<option timestep='0.001' cone='elliptic' impratio='10' solver='Newton' "
       "noslip_iterations='10' gravity='0 0 -9.81'/>\n"
    << "<size nconmax='" << (supports ? 400 : 100) << "' njmax='" << (supports ? 4000 : 1000)
    << "'/>\n<asset>\n";
  const auto pieces = convex_decompose(o.outline);
  for (size_t i = 0; i < pieces.size(); ++i) {
    x << "<mesh name='m" << i << "' vertex='";
    for (Vec2 q : pieces[i])
      x << q.x << " " << q.y << " 0 " << q.x << " " << q.y << " " << h << " ";
    x << "'/>\n";
  }
  x << "</asset>\n<worldbody>\n"
    << "<geom type='plane' size='2 2 0.1' friction='" << mu_g << " "
    << (supports ? 0.0 : mu_g * mean_r) << " 0' condim='" << (supports ? 3 : 4)
    << "' contype='1' conaffinity='1'/>\n"
    << "<body name='object' pos='0 0 0'>\n<freejoint/>\n"
    << "<inertial pos='" << fp.com_B.x << " " << fp.com_B.y << " " << h / 2 << "' mass='" << fp.mass
    << "' diaginertia='" << fp.inertia / 2 + fp.mass * h * h / 12 << " "
    << fp.inertia / 2 + fp.mass * h * h / 12 << " " << fp.inertia << "'/>\n";
  // contype/conaffinity: the floor (1) meets the meshes or the spheres, the pusher (2) the meshes.
  for (size_t i = 0; i < pieces.size(); ++i)
    x << "<geom type='mesh' mesh='m" << i << "' friction='0 0 0' condim='4' mass='0' contype='"
      << (supports ? 2 : 3) << "' conaffinity='" << (supports ? 2 : 3) << "'/>\n";
  if (supports)
    for (const auto& p : fp.points)
      x << "<geom type='sphere' size='0.001' pos='" << p.r_B.x << " " << p.r_B.y
        << " 0.001' friction='0 0 0' condim='3' mass='0' contype='1' conaffinity='1'/>\n";
  // The pusher on two slide joints, its velocity set every step (a heavy drive, as pushbench's
  // robot): a mocap body would be teleported, and MuJoCo's friction would see it at rest.
  x << "</body>\n<body name='pusher' pos='" << robot.x << " " << robot.y << " " << h / 2 + 0.003
    << "'>\n<joint name='px' type='slide' axis='1 0 0'/><joint name='py' type='slide' "
       "axis='0 1 0'/>\n<inertial pos='0 0 0' mass='10' diaginertia='0.01 0.01 0.01'/>\n<geom "
       "type='cylinder' size='"
    << R << " " << h / 2 << "' friction='" << mu_c
    << " 0 0' condim='3' contype='2' conaffinity='2' "
       "mass='0'/>\n</body>\n</worldbody>\n</mujoco>\n";
  return x.str();
}

/// A loaded model and its data, with the pusher driven along `dir` at `speed` (m/s).
class MjScene {
 public:
  MjScene(mjModel* m, Vec2 start, Vec2 dir, double speed)
      : m_(m), d_(mj_makeData(m)), start_(start), dir_(dir), speed_(speed), pos_(start) {
    obj_ = mj_name2id(m, mjOBJ_BODY, "object");
    pusher_geom_ = m->body_geomadr[mj_name2id(m, mjOBJ_BODY, "pusher")];
    px_ = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "px")];
    py_ = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "py")];
    pqx_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "px")];
    pqy_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "py")];
  }
  ~MjScene() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MjScene(const MjScene&) = delete;
  MjScene& operator=(const MjScene&) = delete;

  double time() const { return d_->time; }
  Vec2 pusher() const { return pos_; }
  double yaw() const {
    const mjtNum* q = d_->xquat + 4 * obj_;
    return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
  }
  Pose2 object_pose() const { return {{d_->xpos[3 * obj_], d_->xpos[3 * obj_ + 1]}, yaw()}; }
  /// The object's centre of mass (m).
  Vec2 object_com() const { return {d_->xipos[3 * obj_], d_->xipos[3 * obj_ + 1]}; }
  /// The pusher and the object touch this step.
  bool touching() const { return contact() != nullptr; }
  /// One step with the pusher held at its speed (or still).
  void step(bool drive = true) {
    d_->qvel[px_] = drive ? dir_.x * speed_ : 0.0;
    d_->qvel[py_] = drive ? dir_.y * speed_ : 0.0;
    mj_step(m_, d_);
    pos_ = start_ + Vec2{d_->qpos[pqx_], d_->qpos[pqy_]};
  }
  void settle(int steps) {
    for (int i = 0; i < steps; ++i) mj_step(m_, d_);
  }
  /// The pusher's velocity along the contact's tangent relative to the object's surface there
  /// (m/s), 0 without a contact: the sliding of the contact this step.
  double slip_speed() const {
    const mjContact* c = contact();
    if (!c) return 0.0;
    const Vec2 cp{c->pos[0], c->pos[1]};
    const Vec2 n = normalized(cp - pos_);
    const Vec2 t{-n.y, n.x};
    // The object's velocity at cp from its free joint (world-frame linear velocity of the body's
    // centre of mass, and angular velocity).
    mjtNum vel[6];
    mj_objectVelocity(m_, d_, mjOBJ_BODY, obj_, vel, 0);
    const Vec2 v_obj = Vec2{vel[3], vel[4]} + cross(vel[2], cp - object_com());
    return dot(Vec2{d_->qvel[px_], d_->qvel[py_]} - v_obj, t);
  }
  double timestep() const { return m_->opt.timestep; }

 private:
  const mjContact* contact() const {
    for (int i = 0; i < d_->ncon; ++i)
      if (d_->contact[i].geom1 == pusher_geom_ || d_->contact[i].geom2 == pusher_geom_)
        return &d_->contact[i];
    return nullptr;
  }
  mjModel* m_;
  mjData* d_;
  const Vec2 start_, dir_;
  const double speed_;
  Vec2 pos_;
  int obj_ = 0, pusher_geom_ = 0, px_ = 0, py_ = 0, pqx_ = 0, pqy_ = 0;
};

/// The model of `o` pushed from `start`, through a temporary XML file; nullptr (logged) if MuJoCo
/// refuses it.
mjModel* load_model(const ObjectDef& o, double R, Vec2 start, bool supports) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("pushbench-mj-" + std::to_string(::getpid()) + ".xml"))
                               .string();
  {
    std::ofstream f(path);
    f << model_xml(o, make_footprint(o), R, start, o.ground_friction, o.contact_friction, supports);
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  std::filesystem::remove(path);
  if (!m) std::fprintf(stderr, "mujoco: %s\n", err);
  return m;
}

MjRun mujoco_push(const ObjectDef& o, const CanonicalPush& push, double R, double speed,
                  double distance, bool supports) {
  MjRun out;
  const Vec2 dir = rotate(push.normal, push.angle);
  const Vec2 start = push.contact - push.normal * R - dir * 0.005;
  mjModel* m = load_model(o, R, start, supports);
  if (!m) return out;
  MjScene sc(m, start, dir, speed);
  const auto wall0 = std::chrono::steady_clock::now();
  sc.settle(200);  // the object on the floor first
  const double t0 = sc.time();
  while (!sc.touching() && sc.time() - t0 < 2.0) sc.step();
  for (int i = 0; i < 25; ++i)
    sc.step();  // let the contact establish (25 ms, as pushbench's 6 ticks)
  const double th0 = sc.yaw();
  const Vec2 p0 = sc.pusher();
  long n = 0;
  const auto record = [&] {
    if (n++ % 33 != 0) return;  // 1 kHz steps: about 30 Hz
    out.object_path.push_back(sc.object_pose());
    out.pusher_path.push_back(sc.pusher());
  };
  record();
  double slid = 0.0;
  while (norm(sc.pusher() - p0) < distance) {
    sc.step();
    record();
    slid += sc.slip_speed() * sc.timestep();
  }
  const double pushed = norm(sc.pusher() - p0);
  out.rotation_per_metre = wrap_angle(sc.yaw() - th0) / pushed;
  out.slip = slid / pushed;
  const Vec2 at_stop = sc.object_com();
  for (int i = 0; i < 1000; ++i) {  // the pusher stopped: 1 s
    sc.step(false);
    record();
  }
  out.drift = norm(sc.object_com() - at_stop);
  out.sim_time = sc.time();
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.ok = true;
  return out;
}

/// Each canonical push 5 cm long in pushbench and in MuJoCo (meshes, support spheres), the paths
/// written to `file`; false (logged) when it cannot be written.
bool write_paths(const std::string& file, const SceneDef& scene,
                 const std::vector<ObjectDef>& objects, double speed) {
  const double R = scene.robot.radius, path_distance = 0.05;
  const std::vector<CanonicalPush> pushes = canonical_pushes(objects, R);
  std::vector<PathRun> runs = pushbench_paths(scene, objects, pushes, speed, path_distance);
  for (const CanonicalPush& p : pushes) {
    const ObjectDef& o = object_of(objects, p);
    for (bool supports : {false, true}) {
      MjRun mj = mujoco_push(o, p, R, speed, path_distance, supports);
      if (!mj.ok) continue;
      runs.push_back({p.name, p.object, supports ? "MuJoCo, support spheres" : "MuJoCo, meshes",
                      std::move(mj.object_path), std::move(mj.pusher_path)});
    }
  }
  try {
    write_file_atomically(file, push_paths_json(runs, path_distance));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
  std::fprintf(stderr, "wrote %s (%zu paths)\n", file.c_str(), runs.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // --paths FILE: also push each object 5 cm in both simulators and write the paths there
  // (pushbench figure pushes --paths FILE).
  std::string paths_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--paths" && i + 1 < argc) {
      paths_file = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--paths FILE.json]\n", argv[0]);
      return 2;
    }
  }
  // MuJoCo's warnings to stderr, not to a MUJOCO_LOG.TXT in whatever directory this runs in.
  mju_user_warning = [](const char* msg) { std::fprintf(stderr, "mujoco: %s\n", msg); };
  const double speed = 0.05, distance = 0.005;
  const Setup s = load_setup("default", "box");
  std::vector<ObjectDef> objects;
  for (const char* n : {"box", "disk", "L-shape", "scissors"})
    objects.push_back(load_setup("default", n).object);
  const double R = s.scene.robot.radius;
  std::printf(
      "| push | oracle | oracle (rad/m) | pushbench (rad/m) | MuJoCo, meshes (rad/m) | MuJoCo, "
      "support spheres (rad/m) | error pushbench / meshes / spheres | slip pushbench / meshes / "
      "spheres | drift pushbench / meshes / spheres (mm) "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  double pb_sim = 0, pb_wall = 0, mj_sim = 0, mj_wall = 0, sp_sim = 0, sp_wall = 0;
  int sticking = 0, pb_in = 0, mj_in = 0, sp_in = 0;
  for (const CanonicalPush& p : canonical_pushes(objects, R)) {
    const ObjectDef& o = object_of(objects, p);
    const PushMotion a =
        quasi_static_push(analytic_push(o, p, R), rotate(p.normal, p.angle) * speed);
    const PushRun r = simulate_push(s.scene, o, p, speed, distance);
    const MjRun mj = mujoco_push(o, p, R, speed, distance, false);
    const MjRun sp = mujoco_push(o, p, R, speed, distance, true);
    auto err = [&](double v) { return rotation_error(a.rotation_per_metre, v); };
    auto shown = [&](RotationError e) {
      char b[32];
      std::snprintf(b, sizeof b, e.absolute ? "%.3f rad/m" : "%.1f %%",
                    e.absolute ? e.value : 100 * e.value);
      return std::string(b);
    };
    if (a.sticking) {
      ++sticking;
      pb_in += err(r.rotation_per_metre).within();
      mj_in += mj.ok && err(mj.rotation_per_metre).within();
      sp_in += sp.ok && err(sp.rotation_per_metre).within();
    }
    sp_sim += sp.sim_time;
    sp_wall += sp.wall_time;
    pb_sim += r.sim_time;
    pb_wall += r.wall_time;
    mj_sim += mj.sim_time;
    mj_wall += mj.wall_time;
    auto rot = [](const MjRun& x) {
      char b[32];
      std::snprintf(b, sizeof b, "%+.3f", x.rotation_per_metre);
      return x.ok ? std::string(b) : std::string("failed");
    };
    std::printf(
        "| %s | %s | %+.3f | %+.3f | %s | %s | %s / %s / %s | %+.2f / %+.2f / %+.2f | "
        "%.2f / %.2f / %.2f |\n",
        p.name.c_str(), a.sticking ? "sticks" : "slides", a.rotation_per_metre,
        r.rotation_per_metre, rot(mj).c_str(), rot(sp).c_str(),
        shown(err(r.rotation_per_metre)).c_str(),
        mj.ok ? shown(err(mj.rotation_per_metre)).c_str() : "-",
        sp.ok ? shown(err(sp.rotation_per_metre)).c_str() : "-", r.slip, mj.slip, sp.slip,
        1000 * r.drift, 1000 * mj.drift, 1000 * sp.drift);
  }
  std::printf(
      "\nsticking pushes within 5 %% of the oracle: pushbench %d of %d, MuJoCo meshes %d, support "
      "spheres %d; simulated s per wall s: pushbench %.0f (%.0f Hz), MuJoCo meshes %.0f, spheres "
      "%.0f (1 kHz); pushbench / MuJoCo %.1f and %.1f\n",
      pb_in, sticking, mj_in, sp_in, pb_sim / pb_wall, 1.0 / s.scene.time_step, mj_sim / mj_wall,
      sp_sim / sp_wall, (pb_sim / pb_wall) / (mj_sim / mj_wall),
      (pb_sim / pb_wall) / (sp_sim / sp_wall));
  if (!paths_file.empty() && !write_paths(paths_file, s.scene, objects, speed)) return 1;
  return 0;
}
