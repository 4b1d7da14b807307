#include "engine/collect/collect.h"

#include <cmath>
#include <cstdio>

#include "engine/control/push.h"
#include "engine/control/reposition.h"

namespace pushbench {

CollectParams collect_params_for(const ObjectDef& object) {
  CollectParams p;
  p.object_radius = object.marker_bounding_radius();
  return p;
}

std::map<std::string, std::string> strategy_metadata(const SceneDef& scene, const ObjectDef& object,
                                                     const CollectParams& params, uint64_t seed) {
  return {{"object", object.name},
          {"scene", scene.name},
          {"robot_radius", std::to_string(scene.robot.radius)},
          {"object_radius", std::to_string(params.object_radius)},
          {"seed", std::to_string(seed)},
          {"collection", params.active ? "active" : "random"},
          {"physics_rate", std::to_string(scene.physics_rate())}};
}

void add_collection_summary(std::map<std::string, std::string>& meta, const CollectResult& r,
                            const std::vector<PushSample>& samples, const CoverageParams& cp) {
  meta["collection_time"] = std::to_string(r.progress.sim_time);
  meta["samples_initial"] = std::to_string(r.progress.initial);
  meta["samples_supplemental"] = std::to_string(r.progress.supplemental);
  if (!samples.empty()) {
    const Coverage c = coverage_of(samples, cp);
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", c.control_filled());
    meta["coverage_filled"] = b;
    std::snprintf(b, sizeof b, "%.3f", c.motion_filled());
    meta["coverage_motion_filled"] = b;
    meta["coverage_min"] = std::to_string(c.control_min());
    meta["coverage_max"] = std::to_string(c.control_max());
  }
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
bool reset_robot(Rig& rig, double object_radius, double epsilon) {
  const SettledPoses& s = rig.settle();
  const double clear = rig.scene().robot.radius + object_radius + 0.01;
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

/// Active collection: the stance x direction bin to push in next. From where the robot stands in
/// contact, it pushes on when a least covered bin is there; otherwise it goes to the least
/// covered bin nearest round the circle (the shorter walk), ties drawn at random.
struct Choice {
  int contact = 0, direction = 0;
  bool walk = true;  // go round the circle to the stance first
};
Choice choose_bin(const Coverage& cov, Rng& rng, bool in_contact, Vec2 robot_O) {
  const int D = cov.params.direction_bins, C = cov.params.contact_bins;
  const int least = cov.control_min();
  const int here = cov.contact_bin(robot_O);
  if (in_contact)
    for (int d = 0; d < D; ++d)
      if (cov.control[here * D + d] == least) return {here, d, false};
  std::vector<std::pair<int, int>> best;  // (contact, direction) at the least count and distance
  int best_dist = C;
  for (int c = 0; c < C; ++c)
    for (int d = 0; d < D; ++d) {
      if (cov.control[c * D + d] != least) continue;
      const int dist = std::min((c - here + C) % C, (here - c + C) % C);
      if (dist < best_dist) best.clear(), best_dist = dist;
      if (dist == best_dist) best.push_back({c, d});
    }
  const auto& pick = best[std::min<size_t>(best.size() - 1, rng.uniform(0.0, best.size()))];
  return {pick.first, pick.second, true};
}

/// Walks to the stance of `contact` (its bin's angle, jittered within it) on the bound-all circle,
/// closes in on the marker, then pushes at `direction` (jittered within its bin).
PushResult active_push(Rig& rig, const CollectParams& P, const Coverage& cov, Rng& rng,
                       const Choice& ch) {
  const double half_c = kPi / cov.params.contact_bins, half_d = 0.5 * cov.direction_width();
  const double jitter_c = rng.uniform(-half_c, half_c);
  const double jitter_d = rng.uniform(-half_d, half_d);
  const double distance = rng.uniform(P.min_distance, P.max_distance);
  if (ch.walk) {
    const SettledPoses s = rig.settle();
    const BoundAllCircle circle = bound_all(rig, s.X_WO.p, P.object_radius);
    const double angle = s.X_WO.theta + cov.contact_centre(ch.contact) + jitter_c;
    if (rig.scene().obstacles.empty())
      walk_bound_all_circle(rig, circle, angle);
    else
      reposition(rig, circle, circle.centre + unit(angle) * circle.radius, kCircleMargin,
                 WalkOptions{});
    approach_object(rig, P.epsilon);
  }
  const SettledPoses& s = rig.settle();
  const Vec2 to_marker = s.X_WO.p - s.X_WR.p;
  const double heading =
      std::atan2(to_marker.y, to_marker.x) + cov.direction_centre(ch.direction) + jitter_d;
  return execute_push(rig, wrap_angle(heading - s.X_WR.theta), distance, P.epsilon);
}

}  // namespace

bool reset_robot_obj_boundary(Rig& rig, double object_radius, double inset) {
  constexpr double kStep = 0.04;      // m per push back in
  constexpr double kEpsilon = 0.002;  // m: an object that moved less did not move
  for (int attempt = 0; attempt < 3; ++attempt) {
    Vec2 n;
    const SettledPoses s = rig.settle();
    if (!outside_boundary(rig.scene(), s.X_WO.p, inset, &n)) return true;
    // The push-point: on the bound-all circle, on the far side from the table (Fig. 3 c).
    const BoundAllCircle circle = bound_all(rig, s.X_WO.p, object_radius);
    // Among obstacles the walk keeps off them (engine/control/reposition.h).
    const bool walked = rig.scene().obstacles.empty()
                            ? walk_bound_all_circle(rig, circle, std::atan2(n.y, n.x))
                            : reposition(rig, circle, circle.centre + n * circle.radius,
                                         kCircleMargin, WalkOptions{});
    if (!walked) continue;
    // Close in on the object, then push toward the marker until it is back inside with some
    // room (Fig. 3 d).
    if (!reset_robot(rig, object_radius, kEpsilon)) continue;
    for (int k = 0; k < 30; ++k) {
      const SettledPoses& t = rig.settle();
      if (!outside_boundary(rig.scene(), t.X_WO.p, inset + 0.03)) return true;
      face(rig, t.X_WO.p);
      const Vec2 before = rig.settle().X_WO.p;
      move_forward(rig, kStep);
      if (norm(rig.settle().X_WO.p - before) < kEpsilon) break;  // lost contact: start over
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
  const double inset = bound_all(rig, {}, P.object_radius).radius;
  auto report = [&] {
    pg.sim_time = rig.time() - t0;
    if (on_progress) on_progress(pg);
  };
  Coverage cov = coverage_of(reg.samples(), P.coverage);  // a resumed run's samples count
  auto keep = [&](PushSample smp, SampleSource source) {
    smp.source = source;
    reg.add(smp);
    rig.activity().samples = static_cast<int>(reg.samples().size());
    if (on_sample) on_sample(smp);
    (source == SampleSource::kInitial ? pg.initial : pg.supplemental)++;
    cov.add(smp);
  };

  // Initial data collection (Algorithm 1, lines 1-9).
  rig.activity() = JobActivity{};
  rig.activity().job = "collect";
  rig.activity().phase = "initial";
  bool moved = false;  // start with reset_robot(): the robot may not touch the object yet
  const int max_pushes = 20 * P.samples + 100;
  while (pg.initial < P.samples && pg.pushes < max_pushes) {
    if (!moved && !P.active) {  // an active push makes its own way to its stance
      reset_robot(rig, P.object_radius, P.epsilon);
      ++res.robot_resets;
    }
    if (outside_boundary(scene, rig.settle().X_WO.p, inset)) {
      reset_robot_obj_boundary(rig, P.object_radius, inset);
      ++res.boundary_resets;
      reset_robot(rig, P.object_radius, P.epsilon);
    }
    JobActivity& N = rig.activity();
    PushResult pr;
    if (P.active) {
      const SettledPoses& s = rig.settle();
      const Choice ch = choose_bin(cov, rng, moved, s.X_WO.inverse().transform(s.X_WR.p));
      res.walks += ch.walk;
      pr = active_push(rig, P, cov, rng, ch);
      N.has_push = true;
      N.push_from = pr.before.X_WR.p;
      N.push_to = pr.after.X_WR.p;
    } else {
      const double spin_angle = rng.uniform(-P.max_spin, P.max_spin);
      const double distance = rng.uniform(P.min_distance, P.max_distance);
      const Pose2 X_WR = rig.settle().X_WR;
      N.has_push = true;
      N.push_from = X_WR.p;
      N.push_to = X_WR.p + unit(X_WR.theta + spin_angle) * distance;
      pr = execute_push(rig, spin_angle, distance, P.epsilon);
    }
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
    reset_robot(rig, P.object_radius, P.epsilon);
    while (pg.queries < P.max_queries) {
      if (outside_boundary(scene, rig.settle().X_WO.p, inset)) {
        reset_robot_obj_boundary(rig, P.object_radius, inset);
        ++res.boundary_resets;
        reset_robot(rig, P.object_radius, P.epsilon);
      }
      const Vec2 goal = random_goal(rng, scene, inset, rig.settle().X_WO.p, P.goal_min_distance);
      rig.tracker().set_goal(goal);
      DeliveryRequest query;
      query.goal.position = goal;
      query.options = P.evaluation;
      query.object_radius = P.object_radius;
      query.record_track = false;
      const DeliveryResult d = deliver_learned(rig, reg, query, [&](const PushSample& smp) {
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
      if (!d.success() && P.active) {
        // The region this query failed in: the stances that push the object the way it still
        // had to go (the side opposite that direction, as seen from the marker), and their
        // neighbours; a push there for each, in its least covered direction.
        const SettledPoses& s = rig.settle();
        const Vec2 need_O = rotate(goal - s.X_WO.p, -s.X_WO.theta);
        const int C = cov.params.contact_bins, D = cov.params.direction_bins;
        const int centre = cov.contact_bin(-need_O);
        for (int k = 0; k < P.refill; ++k) {
          if (outside_boundary(scene, rig.settle().X_WO.p, inset)) {
            reset_robot_obj_boundary(rig, P.object_radius, inset);
            ++res.boundary_resets;
          }
          const int c = (centre + (k % 3 == 1 ? 1 : k % 3 == 2 ? C - 1 : 0)) % C;
          int d = 0;
          for (int j = 1; j < D; ++j)
            if (cov.control[c * D + j] < cov.control[c * D + d]) d = j;
          const PushResult pr = active_push(rig, P, cov, rng, {c, d, true});
          ++pg.pushes;
          ++res.walks;
          ++res.refills;
          if (pr.object_moved) keep(pr.sample, SampleSource::kSupplemental);
        }
        report();
      }
      if (!d.success()) reset_robot(rig, P.object_radius, P.epsilon);
    }
  }
  pg.sim_time = rig.time() - t0;
  return res;
}

}  // namespace pushbench
