// The one seeded generator type. Passed explicitly; never a global.
#pragma once

#include <cstdint>
#include <random>

namespace pushbench {

/// Deterministic random source: same seed, same sequence (libstdc++ distributions).
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(engine_);
  }
  double normal(double sigma) {
    return sigma > 0.0 ? std::normal_distribution<double>(0.0, sigma)(engine_) : 0.0;
  }
  /// A child generator for a sub-system, so that adding draws in one does not shift another.
  Rng fork() { return Rng(engine_()); }
  uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pushbench
