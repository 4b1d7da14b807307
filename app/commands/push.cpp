// pushbench push: one spin + forward push, printed as a sample in the object frame.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/control/scenario.h"

namespace pushbench::app {

namespace {
struct PushOptions {
  std::string scene = "default";
  std::string object;
  std::string start;
  std::string robot_at;
  double spin_deg = 0.0;
  double forward = 0.0;
  uint64_t seed = 1;
  bool json = false;
};

void print_pose(const char* label, const Pose2& X) {
  std::printf("%-14s x=%+.4f m  y=%+.4f m  theta=%+8.3f deg\n", label, X.p.x, X.p.y,
              rad2deg(X.theta));
}

int run_push(const PushOptions& o) {
  // One push, as the paper's robot makes it: a spin of at most a turn, a few table lengths at most.
  if (!(std::abs(o.spin_deg) <= 360.0)) throw InputError("--spin: must be within [-360, 360] deg");
  if (!(std::abs(o.forward) <= 5.0)) throw InputError("--forward: must be within [-5, 5] m");
  Setup setup = load_setup(o.scene, o.object);
  StartPose start = setup.scene.start_named(o.start);
  if (!o.robot_at.empty()) {
    start.robot = parse_vec2(o.robot_at, "--robot-at");
    start.robot_heading = std::numeric_limits<double>::quiet_NaN();
    if (!setup.scene.on_table(start.robot))
      throw InputError("--robot-at: position lies outside the table");
  }
  spdlog::info("seed {}", o.seed);
  Rig rig(setup.scene, setup.object, start, o.seed);
  const PushResult r = execute_push(rig, deg2rad(o.spin_deg), o.forward);
  const PushSample& s = r.sample;
  const bool ok = r.spin.reached && r.forward.reached;
  if (o.json) {
    nlohmann::json j = {{"seed", o.seed},
                        {"scene", setup.scene.name},
                        {"object", setup.object.name},
                        {"sample",
                         {{"px", s.p.x},
                          {"py", s.p.y},
                          {"rx", s.r.x},
                          {"ry", s.r.y},
                          {"sx", s.s.x},
                          {"sy", s.s.y},
                          {"dtheta", s.dtheta}}},
                        {"robot_before", pose_json(r.before.X_WR)},
                        {"robot_after", pose_json(r.after.X_WR)},
                        {"object_before", pose_json(r.before.X_WO)},
                        {"object_after", pose_json(r.after.X_WO)},
                        {"object_moved", r.object_moved},
                        {"reached", ok},
                        {"forward_error", r.forward.error},
                        {"spin_error", r.spin.error},
                        {"sim_time", rig.time()}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("scene %s, object %s, seed %llu\n", setup.scene.name.c_str(),
                setup.object.name.c_str(), static_cast<unsigned long long>(o.seed));
    std::printf("sample (object frame, m, rad):\npx,py,rx,ry,sx,sy,dtheta\n");
    std::printf("%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.p.x, s.p.y, s.r.x, s.r.y, s.s.x, s.s.y,
                s.dtheta);
    print_pose("robot before", r.before.X_WR);
    print_pose("robot after", r.after.X_WR);
    print_pose("object before", r.before.X_WO);
    print_pose("object after", r.after.X_WO);
    std::printf("object moved: %s; spin error %.2f deg; forward error %.2f mm; sim time %.2f s\n",
                r.object_moved ? "yes" : "no", rad2deg(r.spin.error), r.forward.error * 1000,
                rig.time());
  }
  if (!ok) std::fprintf(stderr, "pushbench: push did not reach its target (blocked?)\n");
  return ok ? kOk : kJobFailed;
}
}  // namespace

void register_push(CLI::App& app, Action& action) {
  auto o = std::make_shared<PushOptions>();
  CLI::App* c = app.add_subcommand("push",
                                   "Run one push (spin, then forward) and print the sample "
                                   "px,py,rx,ry,sx,sy,dtheta in the object frame.");
  add_scene_option(c, o->scene);
  add_object_option(c, o->object, true);
  add_start_option(c, o->start, "Named start pose of the scene (default start if omitted)");
  c->add_option("--robot-at", o->robot_at,
                "Robot start x,y in the table frame (m); faces the object");
  c->add_option("--spin", o->spin_deg, "Spin before pushing (deg, counter-clockwise positive)")
      ->capture_default_str();
  c->add_option("--forward", o->forward, "Forward distance (m; negative = backward)")->required();
  add_seed_option(c, o->seed, "Random seed (noise)");
  add_json_flag(c, o->json);
  c->callback([o, &action] { action = [o] { return run_push(*o); }; });
}

}  // namespace pushbench::app
