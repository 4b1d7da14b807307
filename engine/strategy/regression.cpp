#include "engine/strategy/regression.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <nanoflann.hpp>

#include "engine/core/stats.h"

namespace pushbench {

namespace {

int dims(KeySpace space) {
  switch (space) {
    case KeySpace::kGeneral:
      return 4;
    case KeySpace::kSpecial:
      return 2;
    case KeySpace::kGeneralTurn:
      return 5;
    case KeySpace::kSpecialTurn:
      return 3;
  }
  return 0;
}

/// A sample's coordinate `d` in a key space (m).
double coord(const PushSample& a, KeySpace space, size_t d, double w) {
  const bool general = space == KeySpace::kGeneral || space == KeySpace::kGeneralTurn;
  if (general && d < 2) return d == 0 ? a.p.x : a.p.y;
  if (general) d -= 2;
  if (d < 2) return d == 0 ? a.s.x : a.s.y;
  return w * a.dtheta;
}

/// Squared distance, summed left to right in the key's order (m^2): the same sum in every
/// backend, so that their neighbours and weights agree bit for bit.
double dist2(const PushSample& a, KeySpace space, const Key& q, double w) {
  const int n = dims(space);
  double acc = 0.0;
  for (int d = 0; d < n; ++d) {
    const double e = coord(a, space, d, w) - q.v[d];
    acc = d == 0 ? e * e : acc + e * e;
  }
  return acc;
}

bool closer(const Neighbour& a, const Neighbour& b) {
  return a.dist2 < b.dist2 || (a.dist2 == b.dist2 && a.index < b.index);
}

class BruteForce : public NeighbourSearch {
 public:
  void rebuild(const std::vector<PushSample>& samples, double w) override {
    samples_ = &samples;
    w_ = w;
  }
  void knn(KeySpace space, const Key& q, int k, std::vector<Neighbour>& out) const override {
    out.clear();
    const int n = static_cast<int>(samples_->size());
    k = std::min(k, n);
    // Keep the k best in a small sorted buffer: O(n k), and k is 5.
    for (int i = 0; i < n; ++i) {
      const Neighbour c{i, dist2((*samples_)[i], space, q, w_)};
      if (static_cast<int>(out.size()) == k && !closer(c, out.back())) continue;
      auto at = std::upper_bound(out.begin(), out.end(), c, closer);
      out.insert(at, c);
      if (static_cast<int>(out.size()) > k) out.pop_back();
    }
  }

 private:
  const std::vector<PushSample>* samples_ = nullptr;
  double w_ = 0.0;  // m/rad
};

/// nanoflann adaptor over one key space of the samples.
struct Cloud {
  const std::vector<PushSample>* samples = nullptr;
  KeySpace space = KeySpace::kGeneral;
  double w = 0.0;  // m/rad
  size_t kdtree_get_point_count() const { return samples->size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return coord((*samples)[i], space, d, w); }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

template <int Dim>
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                 Dim, size_t>;

class KdTree : public NeighbourSearch {
 public:
  void rebuild(const std::vector<PushSample>& samples, double w) override {
    samples_ = &samples;
    for (int i = 0; i < 4; ++i) clouds_[i] = Cloud{&samples, static_cast<KeySpace>(i), w};
    // Each tree is built at its space's next query: most runs use two of the four.
    t4_.reset();
    t2_.reset();
    t5_.reset();
    t3_.reset();
  }
  void knn(KeySpace space, const Key& q, int k, std::vector<Neighbour>& out) const override {
    switch (space) {
      case KeySpace::kGeneral:
        return query(t4_, space, q, k, out);
      case KeySpace::kSpecial:
        return query(t2_, space, q, k, out);
      case KeySpace::kGeneralTurn:
        return query(t5_, space, q, k, out);
      case KeySpace::kSpecialTurn:
        return query(t3_, space, q, k, out);
    }
  }

 private:
  template <int Dim>
  void query(std::unique_ptr<Tree<Dim>>& tree, KeySpace space, const Key& q, int k,
             std::vector<Neighbour>& out) const {
    out.clear();
    const size_t n = samples_ ? samples_->size() : 0;
    if (n == 0) return;
    const Cloud& cloud = clouds_[static_cast<int>(space)];
    if (!tree)
      tree = std::make_unique<Tree<Dim>>(Dim, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    // One extra candidate, so that a tie at the k-th place can be broken by index as brute force
    // does.
    const size_t want = std::min(n, static_cast<size_t>(k) + 1);
    size_t idx[16];
    double d2[16];
    assert(want <= 16);
    nanoflann::KNNResultSet<double, size_t, size_t> rs(want);
    rs.init(idx, d2);
    tree->findNeighbors(rs, q.v, nanoflann::SearchParams());
    const size_t got = rs.size();
    for (size_t j = 0; j < got; ++j)
      out.push_back({static_cast<int>(idx[j]), dist2((*samples_)[idx[j]], space, q, cloud.w)});
    // Same distances as brute force (our own sum order), same tie-break.
    std::sort(out.begin(), out.end(), closer);
    if (static_cast<int>(out.size()) > k) out.resize(k);
  }
  const std::vector<PushSample>* samples_ = nullptr;
  Cloud clouds_[4];
  mutable std::unique_ptr<Tree<4>> t4_;
  mutable std::unique_ptr<Tree<2>> t2_;
  mutable std::unique_ptr<Tree<5>> t5_;
  mutable std::unique_ptr<Tree<3>> t3_;
};

}  // namespace

std::unique_ptr<NeighbourSearch> make_search(SearchBackend backend) {
  if (backend == SearchBackend::kBruteForce) return std::make_unique<BruteForce>();
  return std::make_unique<KdTree>();
}

KernelRegression::KernelRegression(std::vector<PushSample> samples, SearchBackend backend,
                                   RegressionParams params)
    : samples_(std::move(samples)), params_(params), search_(make_search(backend)) {
  assert(params_.k >= 1 && params_.k <= 15 && params_.candidates <= 15);
}

void KernelRegression::refresh() const {
  if (!dirty_) return;
  search_->rebuild(samples_, params_.rotation_weight);
  dirty_ = false;
}

void KernelRegression::add(const PushSample& sample) {
  samples_.push_back(sample);
  dirty_ = true;
}

double KernelRegression::quantile_s(double q) const {
  std::vector<double> len;
  len.reserve(samples_.size());
  for (const auto& s : samples_) len.push_back(norm(s.s));
  return quantile(std::move(len), q);
}

GeneralResult KernelRegression::general(Vec2 p, Vec2 s) const {
  return general_in(KeySpace::kGeneral, Key{{p.x, p.y, s.x, s.y, 0}});
}

GeneralResult KernelRegression::general_turn(Vec2 p, Vec2 s, double dtheta) const {
  return general_in(KeySpace::kGeneralTurn,
                    Key{{p.x, p.y, s.x, s.y, params_.rotation_weight * dtheta}});
}

GeneralResult KernelRegression::general_in(KeySpace space, const Key& q) const {
  refresh();
  GeneralResult res;
  search_->knn(space, q, params_.k, scratch_);
  if (scratch_.empty()) return res;
  const double kw2 = params_.kernel_width * params_.kernel_width;
  const double d0 = scratch_.front().dist2;
  double wsum = 0.0;
  Vec2 acc, acc_s;
  double acc_dtheta = 0.0;
  if (log_) log_->indices.clear(), log_->weights.clear();
  for (const auto& n : scratch_) {
    const double w = std::exp(-(n.dist2 - d0) / kw2);
    acc += samples_[n.index].r * w;
    acc_s += samples_[n.index].s * w;
    acc_dtheta += samples_[n.index].dtheta * w;
    wsum += w;
    if (log_) log_->indices.push_back(n.index), log_->weights.push_back(w);
  }
  if (log_) {
    for (double& w : log_->weights) w /= wsum;
    log_->special = false;
    ++log_->queries;
  }
  res.r = acc / wsum;
  res.s = acc_s / wsum;
  res.dtheta = acc_dtheta / wsum;
  res.nearest = std::sqrt(d0);
  res.used = static_cast<int>(scratch_.size());
  return res;
}

SpecialResult KernelRegression::special(Vec2 s, const std::vector<Vec2>& avoid) const {
  return special_in(KeySpace::kSpecial, Key{{s.x, s.y, 0, 0, 0}}, avoid);
}

SpecialResult KernelRegression::special_turn(Vec2 s, double dtheta,
                                             const std::vector<Vec2>& avoid) const {
  return special_in(KeySpace::kSpecialTurn, Key{{s.x, s.y, params_.rotation_weight * dtheta, 0, 0}},
                    avoid);
}

std::optional<SpecialResult> KernelRegression::nearest_direction(
    Vec2 s, double dtheta, bool turn, double min_motion,
    const std::function<bool(const PushSample&)>& allowed, const std::vector<Vec2>& avoid) const {
  const double w = turn ? params_.rotation_weight : 0.0;
  const double want = std::sqrt(dot(s, s) + w * w * dtheta * dtheta);
  if (want <= 0.0) return std::nullopt;
  double best = 0.0;
  std::optional<SpecialResult> res;
  for (const PushSample& a : samples_) {
    const double motion = std::sqrt(dot(a.s, a.s) + w * w * a.dtheta * a.dtheta);
    if (motion < min_motion || passed_over(a.p, avoid) || !allowed(a)) continue;
    const double c = (dot(a.s, s) + w * w * a.dtheta * dtheta) / (motion * want);
    if (c <= best) continue;
    best = c;
    const Vec2 d = a.s - s;
    const double nearest = std::sqrt(dot(d, d) + w * w * (a.dtheta - dtheta) * (a.dtheta - dtheta));
    res = SpecialResult{a.p, a.r, a.s, a.dtheta, nearest, 1};
  }
  return res;
}

bool KernelRegression::passed_over(Vec2 p, const std::vector<Vec2>& avoid) const {
  for (Vec2 a : avoid)
    if (norm(p - a) <= params_.agreement) return true;
  return false;
}

SpecialResult KernelRegression::special_in(KeySpace space, const Key& q,
                                           const std::vector<Vec2>& avoid) const {
  refresh();
  SpecialResult res;
  search_->knn(space, q, avoid.empty() ? params_.k : std::max(params_.k, params_.candidates),
               scratch_);
  if (scratch_.empty()) return res;
  size_t anchor = 0;
  while (anchor < scratch_.size() && passed_over(samples_[scratch_[anchor].index].p, avoid))
    ++anchor;
  if (anchor == scratch_.size()) anchor = 0;
  const double kw2 = params_.kernel_width * params_.kernel_width;
  const double d0 = scratch_[anchor].dist2;
  const Vec2 p0 = samples_[scratch_[anchor].index].p;
  double wsum = 0.0;
  Vec2 pacc, racc, sacc;
  double tacc = 0.0;
  if (log_) log_->indices.clear(), log_->weights.clear();
  for (size_t i = anchor; i < scratch_.size() && res.used < params_.k; ++i) {
    const PushSample& a = samples_[scratch_[i].index];
    // Neighbours from another side of the object would average to a point inside it.
    if (norm(a.p - p0) > params_.agreement) continue;
    const double w = std::exp(-(scratch_[i].dist2 - d0) / kw2);
    pacc += a.p * w;
    racc += a.r * w;
    sacc += a.s * w;
    tacc += a.dtheta * w;
    wsum += w;
    ++res.used;
    if (log_) log_->indices.push_back(scratch_[i].index), log_->weights.push_back(w);
  }
  if (log_) {
    for (double& w : log_->weights) w /= wsum;
    log_->special = true;
    ++log_->queries;
  }
  res.p = pacc / wsum;
  res.r = racc / wsum;
  res.s = sacc / wsum;
  res.dtheta = tacc / wsum;
  res.nearest = std::sqrt(d0);
  return res;
}

}  // namespace pushbench
