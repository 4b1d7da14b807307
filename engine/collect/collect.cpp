#include "engine/collect/collect.h"

#include <cmath>

#include "engine/control/push.h"
#include "engine/control/reposition.h"

namespace pushbench {

CollectParams collect_params_for(const ObjectDef& object) {
  CollectParams p;
  p.delivery.object_radius = object.marker_bounding_radius();
  return p;
}

std::map<std::string, std::string> strategy_metadata(const SceneDef& scene, const ObjectDef& object,
                                                     const CollectParams& params, uint64_t seed) {
  return {{"object", object.name},
          {"scene", scene.name},
          {"robot_radius", std::to_string(scene.robot.radius)},
          {"object_radius", std::to_string(params.delivery.object_radius)},
          {"seed", std::to_string(seed)}};
}

void add_collection_summary(std::map<std::string, std::string>& meta, const CollectResult& r) {
  meta["collection_time"] = std::to_string(r.progress.sim_time);
  meta["samples_initial"] = std::to_string(r.progress.initial);
  meta["samples_supplemental"] = std::to_string(r.progress.supplemental);
}

bool outside_boundary(const SceneDef& scene, Vec2 p, double inset, Vec2* normal) {
  const Vec2 half = scene.table_size * 0.5 - Vec2{inset, inset};
  Vec2 n;
  if (p.x > half.x) n.x = 1;
  if (p.x < -half.x) n.x = -1;
  if (p.y > half.y) n.y = 1;
  if (p.y < -half.y) n.y = -1;
  if (normal) *normal = normalized(n);
  return n.x != 0 || n.y != 0;
}

namespace {

/// reset_robot() with a fast first leg: drive at full speed up to the object's bounding circle,
/// then creep until the object moves.
bool reset_robot(Rig& rig, const DeliveryParams& P, double epsilon) {
  const SettledPoses& s = rig.settle();
  const double clear = rig.scene().robot.radius + P.object_radius + 0.01;
  const double gap = norm(s.X_WO.p - s.X_WR.p) - clear;
  if (gap > 0.02) {
    face(rig, s.X_WO.p);
    move_forward(rig, gap);
  }
  return approach_object(rig, epsilon);
}

Vec2 random_goal(Rng& rng, const SceneDef& scene, double inset, Vec2 object, double min_distance) {
  const Vec2 half = scene.table_size * 0.5 - Vec2{inset, inset};
  Vec2 g;
  for (int i = 0; i < 100; ++i) {
    g = {rng.uniform(-half.x, half.x), rng.uniform(-half.y, half.y)};
    if (norm(g - object) >= min_distance) break;
  }
  return g;
}

}  // namespace

bool reset_robot_obj_boundary(Rig& rig, const DeliveryParams& P, double inset) {
  constexpr double kStep = 0.04;  // m per push back in
  for (int attempt = 0; attempt < 3; ++attempt) {
    Vec2 n;
    const SettledPoses s = rig.settle();
    if (!outside_boundary(rig.scene(), s.X_WO.p, inset, &n)) return true;
    // The push-point: on the bound-all circle, on the far side from the table (Fig. 3 c).
    const BoundAllCircle circle = bound_all(rig, s.X_WO.p, P);
    // Among obstacles the walk keeps off them (engine/control/reposition.h).
    const bool walked = rig.scene().obstacles.empty()
                            ? walk_bound_all_circle(rig, circle, std::atan2(n.y, n.x))
                            : reposition(rig, circle, circle.centre + n * circle.radius,
                                         P.circle_margin, WalkOptions{});
    if (!walked) continue;
    // Close in on the object, then push toward the marker until it is back inside with some
    // room (Fig. 3 d).
    if (!reset_robot(rig, P, P.epsilon)) continue;
    for (int k = 0; k < 30; ++k) {
      const SettledPoses& t = rig.settle();
      if (!outside_boundary(rig.scene(), t.X_WO.p, inset + 0.03)) return true;
      face(rig, t.X_WO.p);
      const Vec2 before = rig.settle().X_WO.p;
      move_forward(rig, kStep);
      if (norm(rig.settle().X_WO.p - before) < P.epsilon) break;  // lost contact: start over
    }
  }
  return !outside_boundary(rig.scene(), rig.settle().X_WO.p, inset);
}

CollectResult collect_strategy(Rig& rig, KernelRegression& reg, const CollectParams& P, Rng& rng,
                               const std::function<void(const PushSample&)>& on_sample,
                               const std::function<void(const CollectProgress&)>& on_progress) {
  CollectResult res;
  CollectProgress& pg = res.progress;
  const double t0 = rig.time();
  const SceneDef& scene = rig.scene();
  const double inset = bound_all(rig, {}, P.delivery).radius;
  auto report = [&] {
    pg.sim_time = rig.time() - t0;
    if (on_progress) on_progress(pg);
  };
  auto keep = [&](PushSample smp, SampleSource source) {
    smp.source = source;
    reg.add(smp);
    rig.notes().samples = static_cast<int>(reg.samples().size());
    if (on_sample) on_sample(smp);
    (source == SampleSource::kInitial ? pg.initial : pg.supplemental)++;
  };

  // Initial data collection (Algorithm 1, lines 1-9).
  rig.notes() = ViewNotes{};
  rig.notes().job = "collect";
  rig.notes().phase = "initial";
  bool moved = false;  // start with reset_robot(): the robot may not touch the object yet
  const int max_pushes = 20 * P.samples + 100;
  while (pg.initial < P.samples && pg.pushes < max_pushes) {
    if (!moved) {
      reset_robot(rig, P.delivery, P.epsilon);
      ++res.robot_resets;
    }
    if (outside_boundary(scene, rig.settle().X_WO.p, inset)) {
      reset_robot_obj_boundary(rig, P.delivery, inset);
      ++res.boundary_resets;
      reset_robot(rig, P.delivery, P.epsilon);
    }
    const double spin_angle = rng.uniform(-P.max_spin, P.max_spin);
    const double distance = rng.uniform(P.min_distance, P.max_distance);
    ViewNotes& N = rig.notes();
    const Pose2 X_WR = rig.settle().X_WR;
    N.has_push = true;
    N.push_from = X_WR.p;
    N.push_to = X_WR.p + unit(X_WR.theta + spin_angle) * distance;
    const PushResult pr = execute_push(rig, spin_angle, distance, P.epsilon);
    N.pushes = ++pg.pushes;
    moved = pr.object_moved;
    // A push that missed tells nothing about the object; only pushes that moved it are kept.
    if (moved) {
      keep(pr.sample, SampleSource::kInitial);
      report();
    }
  }

  // Experimental evaluation (Algorithm 1, lines 10-18).
  if (P.evaluate) {
    reset_robot(rig, P.delivery, P.epsilon);
    while (pg.queries < P.max_queries) {
      if (outside_boundary(scene, rig.settle().X_WO.p, inset)) {
        reset_robot_obj_boundary(rig, P.delivery, inset);
        ++res.boundary_resets;
        reset_robot(rig, P.delivery, P.epsilon);
      }
      const Vec2 goal = random_goal(rng, scene, inset, rig.settle().X_WO.p, P.goal_min_distance);
      rig.tracker().set_goal(goal);
      DeliveryParams dp = P.delivery;
      dp.record_track = false;
      const DeliveryResult d = deliver_learned(rig, reg, goal, dp, [&](const PushSample& smp) {
        keep(smp, SampleSource::kSupplemental);
        pg.pushes++;
      });
      ++pg.queries;
      res.query_success.push_back(d.success());
      pg.in_a_row = d.success() ? pg.in_a_row + 1 : 0;
      report();
      if (pg.in_a_row >= P.consecutive) {
        res.converged = true;
        break;
      }
      if (!d.success()) reset_robot(rig, P.delivery, P.epsilon);
    }
  }
  pg.sim_time = rig.time() - t0;
  return res;
}

}  // namespace pushbench
