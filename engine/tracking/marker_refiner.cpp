#include "engine/tracking/marker_refiner.h"

#include <algorithm>
#include <cmath>

namespace pushbench {

namespace {

constexpr double kRefit = 1.5;  // px searched about the edges once they were fitted

/// Grey level at continuous pixel coordinates (pixel (i, j) covers [i, i + 1) x [j, j + 1), its
/// value at its centre), bilinear; false outside the frame's centres.
bool sample(const GrayImage& im, Vec2 q, double& value) {
  const double x = q.x - 0.5, y = q.y - 0.5;
  if (!(x >= 0.0 && y >= 0.0 && x < im.width - 1 && y < im.height - 1)) return false;
  const int i = static_cast<int>(x), j = static_cast<int>(y);
  const double fx = x - i, fy = y - j;
  const uint8_t* r0 = im.pixels.data() + static_cast<size_t>(j) * im.width + i;
  const uint8_t* r1 = r0 + im.width;
  value = (r0[0] * (1.0 - fx) + r0[1] * fx) * (1.0 - fy) + (r1[0] * (1.0 - fx) + r1[1] * fx) * fy;
  return true;
}

struct Line {
  Vec2 point, direction;  // px; unit
};

/// The projective map of the unit square onto a quad: (0,0), (1,0), (1,1), (0,1) to q[0..3].
struct SquareToQuad {
  double a, b, c, d, e, f, g, h;
  explicit SquareToQuad(const std::array<Vec2, 4>& q) {
    const double dx1 = q[1].x - q[2].x, dx2 = q[3].x - q[2].x,
                 dx3 = q[0].x - q[1].x + q[2].x - q[3].x;
    const double dy1 = q[1].y - q[2].y, dy2 = q[3].y - q[2].y,
                 dy3 = q[0].y - q[1].y + q[2].y - q[3].y;
    const double den = dx1 * dy2 - dx2 * dy1;
    g = std::abs(den) > 1e-12 ? (dx3 * dy2 - dx2 * dy3) / den : 0.0;
    h = std::abs(den) > 1e-12 ? (dx1 * dy3 - dx3 * dy1) / den : 0.0;
    a = q[1].x - q[0].x + g * q[1].x, b = q[3].x - q[0].x + h * q[3].x, c = q[0].x;
    d = q[1].y - q[0].y + g * q[1].y, e = q[3].y - q[0].y + h * q[3].y, f = q[0].y;
  }
  Vec2 operator()(double s, double t) const {
    const double w = g * s + h * t + 1.0;
    return {(a * s + b * t + c) / w, (d * s + e * t + f) / w};
  }
};

/// The edge from `a` to `b` (black inside, white towards `outward`), fitted to the points of
/// steepest dark-to-bright step along its normal; false when too few are found.
bool fit_edge(const GrayImage& im, Vec2 a, Vec2 b, Vec2 centre, double range,
              const MarkerRefinerOptions& o, Line& out) {
  const double length = norm(b - a);
  if (length < 4.0) return false;
  const Vec2 along = (b - a) / length;
  Vec2 normal{-along.y, along.x};
  if (dot(normal, (a + b) * 0.5 - centre) < 0.0) normal = normal * -1.0;
  constexpr double kStep = 0.5;  // px between profile samples
  const int half = static_cast<int>(std::ceil(range / kStep)) + 1;
  double profile[64];
  if (2 * half + 1 > 64) return false;
  std::array<Vec2, 64> pts;
  std::array<double, 64> wts;
  int n = 0;
  const int samples = std::min(o.samples, 64);
  for (int k = 0; k < samples; ++k) {
    // Along the whole edge but its ends, where the two edges' profiles mix: an edge drawn
    // near an axis is a staircase of sub-pixel steps (a camera's pixels or a supersampled
    // drawing), and only points along all of it average the steps out.
    const double u = 0.05 + 0.9 * (k + 0.5) / samples;
    const Vec2 p = a + (b - a) * u;
    bool inside = true;
    for (int m = -half; m <= half && inside; ++m)
      inside = sample(im, p + normal * (m * kStep), profile[m + half]);
    if (!inside) return false;
    // The steepest rise outwards across one pixel marks the step.
    int best = -1;
    double rise = 0.0;
    for (int m = 1; m < 2 * half; ++m) {
      const double d = profile[m + 1] - profile[m - 1];
      if (d > rise) rise = d, best = m;
    }
    if (best < 1 || rise < o.min_step) continue;
    // Where the profile crosses halfway between the black before the step and the white after
    // it: for a blurred step, the edge itself.
    const double lo = *std::min_element(profile, profile + best + 1);
    const double hi = *std::max_element(profile + best, profile + 2 * half + 1);
    const double mid = 0.5 * (lo + hi);
    int m = best;
    while (m > 0 && profile[m] >= mid) --m;
    while (m < 2 * half - 1 && profile[m + 1] < mid) ++m;
    if (!(profile[m] < mid && profile[m + 1] >= mid)) continue;
    const double at = m + (mid - profile[m]) / (profile[m + 1] - profile[m]);
    const Vec2 e = p + normal * ((at - half) * kStep);
    pts[n] = e;
    wts[n] = rise;
    ++n;
  }
  if (n < std::max(3, samples / 2)) return false;
  // Total least squares: the line through the weighted mean along the points' main axis; then
  // once more without the points far off that line (an edge bent where something lies against
  // the marker's ring near a corner).
  auto fit = [&](const bool* keep) {
    Vec2 sp;
    double sw = 0.0;
    for (int k = 0; k < n; ++k)
      if (keep[k]) sp += pts[k] * wts[k], sw += wts[k];
    const Vec2 m = sp / sw;
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (int k = 0; k < n; ++k) {
      if (!keep[k]) continue;
      const Vec2 q = pts[k] - m;
      sxx += wts[k] * q.x * q.x, sxy += wts[k] * q.x * q.y, syy += wts[k] * q.y * q.y;
    }
    out = {m, unit(0.5 * std::atan2(2.0 * sxy, sxx - syy))};
  };
  bool keep[64];
  std::fill(keep, keep + n, true);
  fit(keep);
  std::array<double, 64> off;
  for (int k = 0; k < n; ++k) off[k] = std::abs(cross(out.direction, pts[k] - out.point));
  std::array<double, 64> sorted = off;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.begin() + n);
  const double cut = std::max(o.outlier, 3.0 * sorted[n / 2]);
  int kept = 0;
  for (int k = 0; k < n; ++k) kept += keep[k] = off[k] <= cut;
  if (kept < std::max(3, samples / 2)) return false;
  if (kept < n) fit(keep);
  return true;
}

bool cross_lines(const Line& l1, const Line& l2, Vec2& at) {
  const double den = cross(l1.direction, l2.direction);
  if (std::abs(den) < 0.2) return false;  // edges of a square cross near 90 degrees
  at = l1.point + l1.direction * (cross(l2.point - l1.point, l2.direction) / den);
  return true;
}

}  // namespace

std::optional<TagDetection> refine_marker(const GrayImage& im, const std::array<Vec2, 4>& expected,
                                          const TagPattern& t, int id,
                                          const MarkerRefinerOptions& o) {
  const int W = t.width, B = t.border_width, b = (W - B) / 2;
  if (W <= 0 || B <= 2 || b < 1 || static_cast<int>(t.cells.size()) != W * W) return std::nullopt;
  // The edges are found as the black border's outer edge: every cell just outside it must be
  // white (not so in families with data bits outside the border).
  for (int k = b - 1; k <= W - b; ++k)
    if (!t.cells[(b - 1) * W + k] || !t.cells[(W - b) * W + k] || !t.cells[k * W + b - 1] ||
        !t.cells[k * W + W - b])
      return std::nullopt;
  // Fits from the expected square until the corners stay put: a square that started far off
  // moves a long way in its first fits, and one that does not settle is not taken.
  std::array<Vec2, 4> c = expected;
  bool settled = false;
  for (int it = 0; it < std::max(2, o.max_fits) && !settled; ++it) {
    const Vec2 centre = (c[0] + c[1] + c[2] + c[3]) * 0.25;
    const double range = it == 0 ? o.search : std::min(o.search, kRefit);
    std::array<Line, 4> edges;
    for (int k = 0; k < 4; ++k)
      if (!fit_edge(im, c[k], c[(k + 1) % 4], centre, range, o, edges[k])) return std::nullopt;
    double moved = 0.0;
    for (int k = 0; k < 4; ++k) {
      Vec2 next;
      if (!cross_lines(edges[(k + 3) % 4], edges[k], next)) return std::nullopt;
      moved = std::max(moved, norm(next - c[k]));
      c[k] = next;
    }
    settled = it > 0 && moved < o.settled;
  }
  if (!settled) return std::nullopt;
  // Read every cell through the corners: corner 0 is the border square's cell corner (b, W - b),
  // 1 is (W - b, W - b), 2 is (W - b, b), 3 is (b, b); cell rows run down the pattern.
  const SquareToQuad map(c);
  std::vector<double> value(static_cast<size_t>(W) * W);
  double white = 0.0, black = 0.0;
  int nw = 0, nb = 0;
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      const double s = (x + 0.5 - b) / B, u = (W - b - (y + 0.5)) / B;
      double v;
      if (!sample(im, map(s, u), v)) return std::nullopt;
      value[y * W + x] = v;
      // The white ring and the black border set the threshold; the data cells are read by it.
      const bool frame = x < b + 1 || y < b + 1 || x >= W - b - 1 || y >= W - b - 1;
      if (!frame) continue;
      if (t.cells[y * W + x])
        white += v, ++nw;
      else
        black += v, ++nb;
    }
  if (nw == 0 || nb == 0) return std::nullopt;
  white /= nw, black /= nb;
  if (white - black < o.min_step) return std::nullopt;
  const double threshold = 0.5 * (white + black);
  int wrong = 0, data = 0;
  double margin = 0.0;
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      const double v = value[y * W + x];
      const bool is_white = v > threshold;
      wrong += is_white != static_cast<bool>(t.cells[y * W + x]);
      if (x >= b + 1 && y >= b + 1 && x < W - b - 1 && y < W - b - 1) {
        margin += std::abs(v - threshold);
        ++data;
      }
    }
  if (wrong > o.max_wrong_cells) return std::nullopt;
  TagDetection d;
  d.id = id;
  d.corners = c;
  d.centre = map(0.5, 0.5);
  d.margin = data > 0 ? margin / data : 0.0;
  d.hamming = wrong;
  return d;
}

}  // namespace pushbench
