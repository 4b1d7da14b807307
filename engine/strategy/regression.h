// k-nearest-neighbour Gaussian kernel regression over a pushing strategy (paper Algorithm 2),
// behind one interface with two neighbour searches: brute force and a KD-tree (nanoflann).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "engine/strategy/sample.h"

namespace pushbench {

enum class SearchBackend { kBruteForce, kKdTree };

struct RegressionParams {
  int k = 5;                    // neighbours
  double kernel_width = 0.018;  // Kw (m): the paper's 8 px = 1.8 cm
  double agreement = 0.03;      // special case: neighbours' p within this of the anchor's (m)
  int candidates = 15;          // special case with stances to avoid: neighbours by s considered
  // Queries with a rotation (general_turn, special_turn) weigh a sample's rotation against its
  // displacement: a difference of 1 rad counts as this many metres. A push of the strategies
  // moves the object 3-4 cm and turns it 0.15 rad on average: at 0.1 m/rad the two count alike.
  double rotation_weight = 0.1;  // m/rad
};

/// Result of the general case: push direction for the robot where it stands.
struct GeneralResult {
  Vec2 r;                // weighted mean robot displacement, object frame (m)
  Vec2 s;                // the same neighbours' object displacement: the predicted motion (m)
  double dtheta = 0.0;   // and their object rotation (rad)
  double nearest = 0.0;  // distance to the nearest sample in (px, py, sx, sy) (m)
  int used = 0;          // neighbours averaged
};

/// Result of the special case: where to stand and how to push for a wanted object motion.
struct SpecialResult {
  Vec2 p;                // robot position to push from, object frame (m)
  Vec2 r;                // robot displacement to make from there (m)
  Vec2 s;                // the same neighbours' object displacement: the predicted motion (m)
  double dtheta = 0.0;   // and their object rotation (rad)
  double nearest = 0.0;  // distance to the nearest sample in (sx, sy) (m)
  int used = 0;          // neighbours averaged after the agreement filter
};

/// A neighbour of a query: sample index and squared distance (m^2).
struct Neighbour {
  int index;
  double dist2;
};

/// The key spaces searched: (px, py, sx, sy), (sx, sy), and each with the rotation w * dtheta
/// added (w = RegressionParams::rotation_weight).
enum class KeySpace { kGeneral, kSpecial, kGeneralTurn, kSpecialTurn };

/// A query point in one key space (m); the unused tail is ignored.
struct Key {
  double v[5] = {0, 0, 0, 0, 0};
};

/// Finds the k nearest samples in a key space. Ties break by index so that every backend
/// returns the same set in the same order.
class NeighbourSearch {
 public:
  virtual ~NeighbourSearch() = default;
  /// Rebuilds after samples were added (lazily, per key space, at its next query).
  virtual void rebuild(const std::vector<PushSample>& samples, double rotation_weight) = 0;
  virtual void knn(KeySpace space, const Key& q, int k, std::vector<Neighbour>& out) const = 0;
  void knn_general(Vec2 p, Vec2 s, int k, std::vector<Neighbour>& out) const {
    knn(KeySpace::kGeneral, Key{{p.x, p.y, s.x, s.y, 0}}, k, out);
  }
  void knn_special(Vec2 s, int k, std::vector<Neighbour>& out) const {
    knn(KeySpace::kSpecial, Key{{s.x, s.y, 0, 0, 0}}, k, out);
  }
};
std::unique_ptr<NeighbourSearch> make_search(SearchBackend backend);

/// What the last query chose, for display: sample indices and their weights (summing to 1).
struct QueryLog {
  bool special = false;         // the special case (neighbours by s only)
  std::vector<int> indices;     // into the regression's samples
  std::vector<double> weights;  // normalised, same order
  long queries = 0;             // queries logged so far
};

/// The regression itself. Weights `exp(-d^2 / Kw^2)` are normalised relative to the nearest
/// neighbour (`exp(-(d^2 - d0^2) / Kw^2)`), which gives the same weighted mean without
/// underflowing to 0/0 when every sample is far.
class KernelRegression {
 public:
  KernelRegression(std::vector<PushSample> samples, SearchBackend backend = SearchBackend::kKdTree,
                   RegressionParams params = {});
  GeneralResult general(Vec2 p, Vec2 s) const;
  /// The general case for a wanted displacement `s` and rotation `dtheta` (rad) together.
  GeneralResult general_turn(Vec2 p, Vec2 s, double dtheta) const;
  /// Special case for a wanted object displacement `s`. Stances in `avoid` (object frame, m)
  /// are passed over: the anchor is the nearest candidate by s whose p is not within
  /// `agreement` of one of them (or the nearest, when none is).
  SpecialResult special(Vec2 s, const std::vector<Vec2>& avoid = {}) const;
  /// The special case for a wanted displacement `s` and rotation `dtheta` (rad) together.
  SpecialResult special_turn(Vec2 s, double dtheta, const std::vector<Vec2>& avoid = {}) const;
  /// Where the special case's stance cannot be used: the one sample whose motion (its
  /// displacement and, with `turn`, its rotation weighted by rotation_weight) points most
  /// nearly the way of the wanted `s` (and `dtheta`, rad), among those `allowed`, moving the
  /// object at least `min_motion` (m) and whose stance is not within `agreement` of one in
  /// `avoid` (object frame, m; passed over as by special); none when no such sample has a
  /// motion of positive cosine with the wanted one. Ties break by index.
  std::optional<SpecialResult> nearest_direction(
      Vec2 s, double dtheta, bool turn, double min_motion,
      const std::function<bool(const PushSample&)>& allowed,
      const std::vector<Vec2>& avoid = {}) const;
  /// Adds a supplemental sample, used by the next query.
  void add(const PushSample& sample);
  const std::vector<PushSample>& samples() const { return samples_; }
  const RegressionParams& params() const { return params_; }
  /// The `q` quantile of the strategy's object displacement lengths |s| (m), for the offset.
  double quantile_s(double q) const;
  /// Every later query writes what it chose into `log` (nullptr: none). Not thread-safe: for
  /// a regression that one thread queries (a delivery shown live).
  void set_log(QueryLog* log) { log_ = log; }

 private:
  void refresh() const;
  GeneralResult general_in(KeySpace space, const Key& q) const;
  SpecialResult special_in(KeySpace space, const Key& q, const std::vector<Vec2>& avoid) const;
  /// Whether the stance `p` (object frame, m) is within `agreement` of one in `avoid`.
  bool passed_over(Vec2 p, const std::vector<Vec2>& avoid) const;
  std::vector<PushSample> samples_;
  RegressionParams params_;
  std::unique_ptr<NeighbourSearch> search_;
  mutable bool dirty_ = true;
  mutable std::vector<Neighbour> scratch_;
  QueryLog* log_ = nullptr;
};

}  // namespace pushbench
