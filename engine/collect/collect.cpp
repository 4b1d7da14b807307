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
          {"object_fingerprint", fingerprint(object)},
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

/// The collection's walk round the circle as the paper's: free to leave the table, since the
/// reset's push point lies beyond the edge (Fig. 3 c) and the table is a virtual boundary.
WalkOptions off_table_walk() {
  WalkOptions w;
  w.keep_to_table = false;
  return w;
}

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
      walk_bound_all_circle(rig, circle, angle, off_table_walk());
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
    const bool walked =
        rig.scene().obstacles.empty()
            ? walk_bound_all_circle(rig, circle, std::atan2(n.y, n.x), off_table_walk())
            : reposition(rig, circle, circle.centre + n * circle.radius, kCircleMargin,
                         WalkOptions{});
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

namespace {

/// The push sampler (Algorithm 1, line 4): a random push from where the robot stands, as a turn
/// in place (rad) and a distance (m).
struct RandomPush {
  double spin = 0.0;      // rad
  double distance = 0.0;  // m
};
RandomPush random_push(Rng& rng, const CollectParams& P) {
  RandomPush r;
  r.spin = rng.uniform(-P.max_spin, P.max_spin);
  r.distance = rng.uniform(P.min_distance, P.max_distance);
  return r;
}

/// One run of Algorithm 1: the initial pushes, then the evaluation's queries, on one rig.
class Collection {
 public:
  Collection(Rig& rig, KernelRegression& reg, const CollectParams& P, Rng& rng,
             const std::function<void(const PushSample&)>& on_sample,
             const std::function<void(const CollectProgress&)>& on_progress)
      : rig_(rig),
        reg_(reg),
        P_(P),
        rng_(rng),
        on_sample_(on_sample),
        on_progress_(on_progress),
        t0_(rig.time()),
        inset_(bound_all(rig, {}, P.object_radius).radius),
        cov_(coverage_of(reg.samples(), P.coverage)) {}  // a resumed run's samples count

  CollectResult run() {
    initial();
    if (P_.evaluate) evaluate();
    res_.progress.sim_time = rig_.time() - t0_;
    return res_;
  }

 private:
  /// Initial data collection (Algorithm 1, lines 1-9).
  void initial() {
    rig_.activity() = JobActivity{};
    rig_.activity().job = "collect";
    rig_.activity().phase = "initial";
    CollectProgress& pg = res_.progress;
    bool moved = false;  // start with reset_robot(): the robot may not touch the object yet
    const int max_pushes = 20 * P_.samples + 100;
    while (pg.initial < P_.samples && pg.pushes < max_pushes) {
      if (!moved && !P_.active) {  // an active push makes its own way to its stance
        reset_robot(rig_, P_.object_radius, P_.epsilon);
        ++res_.robot_resets;
      }
      bring_back_if_outside(true);
      const PushResult pr = P_.active ? active_sample(moved) : random_sample();
      rig_.activity().pushes = ++pg.pushes;
      moved = pr.object_moved;
      // A push that missed tells nothing about the object; only pushes that moved it are kept.
      if (moved) {
        keep(pr.sample, SampleSource::kInitial);
        report();
      }
    }
  }

  PushResult random_sample() {
    const RandomPush push = random_push(rng_, P_);
    const Pose2 X_WR = rig_.settle().X_WR;
    JobActivity& N = rig_.activity();
    N.has_push = true;
    N.push_from = X_WR.p;
    N.push_to = X_WR.p + unit(X_WR.theta + push.spin) * push.distance;
    return execute_push(rig_, push.spin, push.distance, P_.epsilon);
  }

  PushResult active_sample(bool in_contact) {
    const SettledPoses& s = rig_.settle();
    const Choice ch = choose_bin(cov_, rng_, in_contact, s.X_WO.inverse().transform(s.X_WR.p));
    res_.walks += ch.walk;
    const PushResult pr = active_push(rig_, P_, cov_, rng_, ch);
    JobActivity& N = rig_.activity();
    N.has_push = true;
    N.push_from = pr.before.X_WR.p;
    N.push_to = pr.after.X_WR.p;
    return pr;
  }

  /// Experimental evaluation (Algorithm 1, lines 10-18): random goal queries, each delivery's
  /// pushes kept as supplemental samples, until `consecutive` successes in a row.
  void evaluate() {
    CollectProgress& pg = res_.progress;
    reset_robot(rig_, P_.object_radius, P_.epsilon);
    while (pg.queries < P_.max_queries) {
      bring_back_if_outside(true);
      const Vec2 goal =
          random_goal(rng_, rig_.scene(), inset_, rig_.settle().X_WO.p, P_.goal_min_distance);
      rig_.tracker().set_goal(goal);
      DeliveryRequest query;
      query.goal.position = goal;
      query.options = P_.evaluation;
      query.object_radius = P_.object_radius;
      query.record_track = false;
      const DeliveryResult d = deliver_learned(rig_, reg_, query, [&](const PushSample& smp) {
        keep(smp, SampleSource::kSupplemental);
        pg.pushes++;
      });
      ++pg.queries;
      res_.query_success.push_back(d.success());
      pg.in_a_row = d.success() ? pg.in_a_row + 1 : 0;
      report();
      if (pg.in_a_row >= P_.consecutive) {
        res_.converged = true;
        break;
      }
      if (!d.success() && P_.active) refill(goal);
      if (!d.success()) reset_robot(rig_, P_.object_radius, P_.epsilon);
    }
  }

  /// Active collection after a failed query: the region it failed in is the stances that push
  /// the object the way it still had to go (the side opposite that direction, as seen from the
  /// marker) and their neighbours; a push there for each, in its least covered direction.
  void refill(Vec2 goal) {
    const SettledPoses& s = rig_.settle();
    const Vec2 need_O = rotate(goal - s.X_WO.p, -s.X_WO.theta);
    const int C = cov_.params.contact_bins, D = cov_.params.direction_bins;
    const int centre = cov_.contact_bin(-need_O);
    for (int k = 0; k < P_.refill; ++k) {
      bring_back_if_outside(false);
      const int c = (centre + (k % 3 == 1 ? 1 : k % 3 == 2 ? C - 1 : 0)) % C;
      int d = 0;
      for (int j = 1; j < D; ++j)
        if (cov_.control[c * D + j] < cov_.control[c * D + d]) d = j;
      const PushResult pr = active_push(rig_, P_, cov_, rng_, {c, d, true});
      ++res_.progress.pushes;
      ++res_.walks;
      ++res_.refills;
      if (pr.object_moved) keep(pr.sample, SampleSource::kSupplemental);
    }
    report();
  }

  /// An object pushed off the table's inner boundary is pushed back (Fig. 3 c, d); then, when
  /// `then_approach`, the robot closes in on it again.
  void bring_back_if_outside(bool then_approach) {
    if (!outside_boundary(rig_.scene(), rig_.settle().X_WO.p, inset_)) return;
    reset_robot_obj_boundary(rig_, P_.object_radius, inset_);
    ++res_.boundary_resets;
    if (then_approach) reset_robot(rig_, P_.object_radius, P_.epsilon);
  }

  void keep(PushSample smp, SampleSource source) {
    smp.source = source;
    reg_.add(smp);
    rig_.activity().samples = static_cast<int>(reg_.samples().size());
    if (on_sample_) on_sample_(smp);
    (source == SampleSource::kInitial ? res_.progress.initial : res_.progress.supplemental)++;
    cov_.add(smp);
  }

  void report() {
    res_.progress.sim_time = rig_.time() - t0_;
    if (on_progress_) on_progress_(res_.progress);
  }

  Rig& rig_;
  KernelRegression& reg_;
  const CollectParams& P_;
  Rng& rng_;
  const std::function<void(const PushSample&)>& on_sample_;
  const std::function<void(const CollectProgress&)>& on_progress_;
  const double t0_;     // s, the rig's time at the start
  const double inset_;  // m, the table's inner boundary: the bound-all circle's radius
  Coverage cov_;
  CollectResult res_;
};

}  // namespace

CollectResult collect_strategy(Rig& rig, KernelRegression& reg, const CollectParams& P, Rng& rng,
                               const std::function<void(const PushSample&)>& on_sample,
                               const std::function<void(const CollectProgress&)>& on_progress) {
  return Collection(rig, reg, P, rng, on_sample, on_progress).run();
}

}  // namespace pushbench
