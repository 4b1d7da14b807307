// Inside the plan module: OMPL made deterministic. Only the plan module's .cpp files include
// this (and so OMPL's headers).
#pragma once

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdint>
#include <memory>
#include <mutex>

#include "engine/core/geometry.h"

namespace pushbench::plan_detail {

namespace ob = ompl::base;
namespace og = ompl::geometric;

inline Pose2 pose_of(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {{se2->getX(), se2->getY()}, se2->getYaw()};
}

inline void quiet_once() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
}

// Determinism: OMPL seeds every generator it makes from one process-wide sequence, so a query's
// draws would depend on how many queries (in any thread) came before it. Each query here seeds
// the planner's, the simplifier's and the sampler's generators from its own seed instead.

/// Uniform and near samples of (x, y) in the bounds and, for SE(2), of the heading.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, uint32_t seed, bool se2)
      : ob::StateSampler(space), se2_(se2) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* s) override {
    const ob::RealVectorBounds& b = bounds();
    set(s, rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]),
        se2_ ? rng_.uniformReal(-kPi, kPi) : 0.0);
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override {
    const Pose2 n = get(near);
    set(s, n.p.x + rng_.uniformReal(-d, d), n.p.y + rng_.uniformReal(-d, d),
        se2_ ? n.theta + rng_.uniformReal(-d, d) : 0.0);
    space_->enforceBounds(s);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    const Pose2 m = get(mean);
    set(s, rng_.gaussian(m.p.x, sd), rng_.gaussian(m.p.y, sd),
        se2_ ? rng_.gaussian(m.theta, sd) : 0.0);
    space_->enforceBounds(s);
  }

 private:
  const ob::RealVectorBounds& bounds() const {
    return se2_ ? space_->as<ob::SE2StateSpace>()->getBounds()
                : space_->as<ob::RealVectorStateSpace>()->getBounds();
  }
  Pose2 get(const ob::State* s) const {
    if (se2_) return pose_of(s);
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return {{v->values[0], v->values[1]}, 0.0};
  }
  void set(ob::State* s, double x, double y, double yaw) const {
    if (se2_) {
      auto* q = s->as<ob::SE2StateSpace::StateType>();
      q->setXY(x, y);
      q->setYaw(wrap_angle(yaw));
    } else {
      auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      v->values[0] = x;
      v->values[1] = y;
    }
  }
  bool se2_;
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, uint32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal,
                   const ob::OptimizationObjectivePtr& obj, uint32_t seed)
      : og::PathSimplifier(si, goal, obj) {
    rng_.setLocalSeed(seed);
  }
};

/// Seeds of one query's three generators, from its seed (never 0: OMPL takes 0 as "unset").
inline uint32_t sub_seed(uint32_t seed, uint32_t k) {
  uint64_t z = (static_cast<uint64_t>(seed) << 2 | k) + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<uint32_t>((z ^ (z >> 31)) | 1u);
}

/// The table's bounds on a space's (x, y), and the query's seeded sampler.
template <class Space>
void bound_to_table(Space& space, Vec2 table, uint32_t seed, bool se2) {
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, -0.5 * table.x);
  bounds.setHigh(0, 0.5 * table.x);
  bounds.setLow(1, -0.5 * table.y);
  bounds.setHigh(1, 0.5 * table.y);
  space.setBounds(bounds);
  space.setStateSamplerAllocator([s = sub_seed(seed, 0), se2](const ob::StateSpace* sp) {
    return std::make_shared<SeededSampler>(sp, s, se2);
  });
}

}  // namespace pushbench::plan_detail
