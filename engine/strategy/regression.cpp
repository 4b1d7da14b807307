#include "engine/strategy/regression.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <nanoflann.hpp>

namespace pushbench {

namespace {

double dist2_general(const PushSample& a, Vec2 p, Vec2 s) {
  const double d0 = a.p.x - p.x, d1 = a.p.y - p.y, d2 = a.s.x - s.x, d3 = a.s.y - s.y;
  return ((d0 * d0 + d1 * d1) + d2 * d2) + d3 * d3;
}
double dist2_special(const PushSample& a, Vec2 s) {
  const double d0 = a.s.x - s.x, d1 = a.s.y - s.y;
  return d0 * d0 + d1 * d1;
}
bool closer(const Neighbour& a, const Neighbour& b) {
  return a.dist2 < b.dist2 || (a.dist2 == b.dist2 && a.index < b.index);
}

class BruteForce : public NeighbourSearch {
 public:
  void rebuild(const std::vector<PushSample>& samples) override { samples_ = &samples; }
  void knn_general(Vec2 p, Vec2 s, int k, std::vector<Neighbour>& out) const override {
    select([&](const PushSample& a) { return dist2_general(a, p, s); }, k, out);
  }
  void knn_special(Vec2 s, int k, std::vector<Neighbour>& out) const override {
    select([&](const PushSample& a) { return dist2_special(a, s); }, k, out);
  }

 private:
  template <typename F>
  void select(F dist2, int k, std::vector<Neighbour>& out) const {
    out.clear();
    const int n = static_cast<int>(samples_->size());
    k = std::min(k, n);
    // Keep the k best in a small sorted buffer: O(n k), and k is 5.
    for (int i = 0; i < n; ++i) {
      const Neighbour c{i, dist2((*samples_)[i])};
      if (static_cast<int>(out.size()) == k && !closer(c, out.back())) continue;
      auto at = std::upper_bound(out.begin(), out.end(), c, closer);
      out.insert(at, c);
      if (static_cast<int>(out.size()) > k) out.pop_back();
    }
  }
  const std::vector<PushSample>* samples_ = nullptr;
};

/// nanoflann adaptor over one of the two key spaces of the samples.
template <int Dim>
struct Cloud {
  const std::vector<PushSample>* samples = nullptr;
  size_t kdtree_get_point_count() const { return samples->size(); }
  double kdtree_get_pt(size_t i, size_t d) const {
    const PushSample& s = (*samples)[i];
    if constexpr (Dim == 4) {
      switch (d) {
        case 0:
          return s.p.x;
        case 1:
          return s.p.y;
        case 2:
          return s.s.x;
        default:
          return s.s.y;
      }
    } else {
      return d == 0 ? s.s.x : s.s.y;
    }
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

template <int Dim>
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud<Dim>>,
                                                 Cloud<Dim>, Dim, size_t>;

class KdTree : public NeighbourSearch {
 public:
  void rebuild(const std::vector<PushSample>& samples) override {
    samples_ = &samples;
    c4_.samples = c2_.samples = &samples;
    // The constructors build the trees.
    t4_ = std::make_unique<Tree<4>>(4, c4_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    t2_ = std::make_unique<Tree<2>>(2, c2_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }
  void knn_general(Vec2 p, Vec2 s, int k, std::vector<Neighbour>& out) const override {
    const double q[4] = {p.x, p.y, s.x, s.y};
    query(*t4_, q, k, out, [&](const PushSample& a) { return dist2_general(a, p, s); });
  }
  void knn_special(Vec2 s, int k, std::vector<Neighbour>& out) const override {
    const double q[2] = {s.x, s.y};
    query(*t2_, q, k, out, [&](const PushSample& a) { return dist2_special(a, s); });
  }

 private:
  template <typename T, typename F>
  void query(const T& tree, const double* q, int k, std::vector<Neighbour>& out, F dist2) const {
    out.clear();
    const size_t n = samples_ ? samples_->size() : 0;
    if (n == 0) return;
    // One extra candidate, so that a tie at the k-th place can be broken by index as brute force
    // does.
    const size_t want = std::min(n, static_cast<size_t>(k) + 1);
    size_t idx[16];
    double d2[16];
    assert(want <= 16);
    nanoflann::KNNResultSet<double, size_t, size_t> rs(want);
    rs.init(idx, d2);
    tree.findNeighbors(rs, q, nanoflann::SearchParams());
    const size_t got = rs.size();
    for (size_t i = 0; i < got; ++i)
      out.push_back({static_cast<int>(idx[i]), dist2((*samples_)[idx[i]])});
    // Same distances as brute force (our own sum order), same tie-break.
    std::sort(out.begin(), out.end(), closer);
    if (static_cast<int>(out.size()) > k) out.resize(k);
  }
  const std::vector<PushSample>* samples_ = nullptr;
  Cloud<4> c4_;
  Cloud<2> c2_;
  std::unique_ptr<Tree<4>> t4_;
  std::unique_ptr<Tree<2>> t2_;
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
  search_->rebuild(samples_);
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
  if (len.empty()) return 0.0;
  const size_t i =
      std::min(len.size() - 1, static_cast<size_t>(std::clamp(q, 0.0, 1.0) * len.size()));
  std::nth_element(len.begin(), len.begin() + i, len.end());
  return len[i];
}

GeneralResult KernelRegression::general(Vec2 p, Vec2 s) const {
  refresh();
  GeneralResult res;
  search_->knn_general(p, s, params_.k, scratch_);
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
  refresh();
  SpecialResult res;
  search_->knn_special(s, avoid.empty() ? params_.k : std::max(params_.k, params_.candidates),
                       scratch_);
  if (scratch_.empty()) return res;
  auto avoided = [&](Vec2 p) {
    for (Vec2 a : avoid)
      if (norm(p - a) <= params_.agreement) return true;
    return false;
  };
  size_t anchor = 0;
  while (anchor < scratch_.size() && avoided(samples_[scratch_[anchor].index].p)) ++anchor;
  if (anchor == scratch_.size()) anchor = 0;
  const double kw2 = params_.kernel_width * params_.kernel_width;
  const double d0 = scratch_[anchor].dist2;
  const Vec2 p0 = samples_[scratch_[anchor].index].p;
  double wsum = 0.0;
  Vec2 pacc, racc;
  if (log_) log_->indices.clear(), log_->weights.clear();
  for (size_t i = anchor; i < scratch_.size() && res.used < params_.k; ++i) {
    const PushSample& a = samples_[scratch_[i].index];
    // Neighbours from another side of the object would average to a point inside it.
    if (norm(a.p - p0) > params_.agreement) continue;
    const double w = std::exp(-(scratch_[i].dist2 - d0) / kw2);
    pacc += a.p * w;
    racc += a.r * w;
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
  res.nearest = std::sqrt(d0);
  return res;
}

}  // namespace pushbench
