#include "camera/sim_camera.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "draw/hard_raster.h"
#include "engine/control/rig.h"
#include "engine/core/polygon.h"
#include "engine/tracking/tag_detector.h"

namespace pushbench::camera {

namespace {

constexpr int kSuper = 2;  // supersampling factor: hard-edged cells, averaged down

draw::Rgba grey(uint8_t v) { return {v, v, v, 255}; }

/// Points of a polygon with long edges split, so that lens distortion bends them.
std::vector<Vec2> subdivided(const Polygon& p, double step) {
  std::vector<Vec2> out;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % p.size()];
    const int n = std::max(1, static_cast<int>(std::ceil(norm(b - a) / step)));
    for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return out;
}

}  // namespace

struct CameraRenderer::Mats {
  cv::Mat gain;   // CV_32F view of gain_
  cv::Mat noise;  // CV_32F scratch
  cv::RNG rng{1};
  std::vector<uint8_t> big;  // the supersampled window, reused
};

void CameraRenderer::set_seed(uint64_t seed) { mats_->rng = cv::RNG(seed ? seed : 1); }

CameraRenderer::CameraRenderer(const CameraDef& def)
    : def_(def), model_(ceiling_camera(def)), mats_(std::make_unique<Mats>()) {
  gain_.resize(static_cast<size_t>(def.width) * def.height);
  const double r_max = std::hypot(0.5 * def.width, 0.5 * def.height);
  for (int y = 0; y < def.height; ++y)
    for (int x = 0; x < def.width; ++x) {
      const double dx = x + 0.5 - 0.5 * def.width, dy = y + 0.5 - 0.5 * def.height;
      gain_[static_cast<size_t>(y) * def.width + x] =
          static_cast<float>(1.0 - def.vignetting * (dx * dx + dy * dy) / (r_max * r_max));
    }
  mats_->gain = cv::Mat(def.height, def.width, CV_32F, gain_.data());
}

CameraRenderer::~CameraRenderer() = default;

const TagPattern& CameraRenderer::pattern(int id) const {
  // tag_pattern() builds the whole family each call: keep each marker's cells once drawn.
  auto it = patterns_.find(id);
  if (it == patterns_.end()) it = patterns_.emplace(id, tag_pattern(def_.family, id)).first;
  return it->second;
}

const CameraRenderer::StaticPx& CameraRenderer::static_px(const SceneView& v) const {
  if (static_.valid && static_.table_size == v.table_size && static_.obstacles_W == v.obstacles)
    return static_;
  auto project = [&](const Polygon& p, double step) {
    Polygon out;
    for (Vec2 q : subdivided(p, step)) out.push_back(model_.project(q));
    return out;
  };
  const Vec2 h = v.table_size * 0.5;
  static_.table = project({{-h.x, -h.y}, {h.x, -h.y}, {h.x, h.y}, {-h.x, h.y}}, 0.02);
  static_.obstacles.clear();
  for (const Polygon& o : v.obstacles) static_.obstacles.push_back(project(o, 0.02));
  static_.table_size = v.table_size;
  static_.obstacles_W = v.obstacles;
  static_.valid = true;
  return static_;
}

namespace {

/// Paints one window of a camera frame, supersampled: table metres through the camera model to
/// the window's pixels, shapes the window does not see dropped rather than scanned row by row.
class FramePainter {
 public:
  FramePainter(draw::Canvas& c, const CameraModel& model, PixelRect window)
      : c_(c), model_(model), window_(window) {}

  draw::Px px(Vec2 p_W) const { return in_window(model_.project(p_W)); }
  draw::Px in_window(Vec2 q) const {
    return {(q.x - window_.x0) * kSuper, (q.y - window_.y0) * kSuper};
  }
  std::vector<draw::Px> poly(const std::vector<Vec2>& ps) const {
    std::vector<draw::Px> out;
    for (Vec2 p : ps) out.push_back(px(p));
    return out;
  }
  /// A polygon already in frame pixels, in the window's.
  std::vector<draw::Px> frame_poly(const Polygon& frame_px) const {
    std::vector<draw::Px> out;
    for (Vec2 q : frame_px) out.push_back(in_window(q));
    return out;
  }
  bool overlaps(const std::vector<draw::Px>& pts) const {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (draw::Px q : pts)
      x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y),
      y1 = std::max(y1, q.y);
    return x1 >= 0.0 && y1 >= 0.0 && x0 <= c_.width && y0 <= c_.height;
  }
  void fill(std::vector<draw::Px> pts, draw::Rgba colour) {
    if (overlaps(pts)) c_.fill(std::move(pts), colour, false);
  }
  /// A marker of pattern `t`: its white square, then runs of black cells along each row (fewer,
  /// larger quads).
  void marker(const MarkerView& m, const TagPattern& t) {
    const double cell = m.size / t.border_width;  // the marker's size is its black square
    const double half = 0.5 * t.width * cell;
    auto at = [&](int cx, int cy) {
      return m.X_WM.transform({-half + cx * cell, half - cy * cell});
    };
    const std::vector<draw::Px> square =
        poly({at(0, t.width), at(t.width, t.width), at(t.width, 0), at(0, 0)});
    if (!overlaps(square)) return;
    c_.fill(square, grey(235), false);
    for (int y = 0; y < t.width; ++y)
      for (int x = 0; x < t.width;) {
        if (t.cells[y * t.width + x]) {
          ++x;
          continue;
        }
        int e = x;
        while (e < t.width && !t.cells[y * t.width + e]) ++e;
        fill(poly({at(x, y + 1), at(e, y + 1), at(e, y), at(x, y)}), grey(25));
        x = e;
      }
  }

 private:
  draw::Canvas& c_;
  const CameraModel& model_;
  const PixelRect window_;
};

}  // namespace

draw::Canvas CameraRenderer::draw(const SceneView& v, const std::vector<Polygon>& occluders,
                                  PixelRect window) const {
  if (window.empty()) window = {0, 0, def_.width, def_.height};
  draw::Canvas c;
  c.width = (window.x1 - window.x0) * kSuper;
  c.height = (window.y1 - window.y0) * kSuper;
  c.background = grey(60);  // the floor around the table
  FramePainter paint(c, model_, window);
  // The table and the obstacles do not move: their outlines in frame pixels are kept.
  const StaticPx& st = static_px(v);
  const Vec2 x0{double(window.x0), double(window.y0)}, x1{double(window.x1), double(window.y1)};
  if (contains(st.table, x0) && contains(st.table, {x1.x, x0.y}) && contains(st.table, x1) &&
      contains(st.table, {x0.x, x1.y}))
    c.background = grey(170);  // the window lies on the table
  else
    paint.fill(paint.frame_poly(st.table), grey(170));
  for (const Polygon& o : st.obstacles) paint.fill(paint.frame_poly(o), grey(110));
  auto marker = [&](const MarkerView& m) {
    if (m.size > 0.0 && m.id >= 0) paint.marker(m, pattern(m.id));
  };
  for (const MarkerView& m : v.markers) marker(m);
  // The goal marker lies on the table: the object and the robot hide it when over it.
  if (v.activity.has_goal && v.goal_marker_id >= 0)
    marker({v.goal_marker_id, {v.activity.goal, 0.0}, v.object_marker.size});
  if (!v.object_outline.empty())
    paint.fill(paint.poly(subdivided(v.object_outline, 0.01)), grey(205));
  if (v.robot_radius > 0.0) {
    std::vector<Vec2> disc;
    for (int i = 0; i < 64; ++i)
      disc.push_back(v.X_WR.p + unit(2.0 * kPi * i / 64) * v.robot_radius);
    paint.fill(paint.poly(disc), grey(120));
  }
  marker(v.object_marker);
  marker(v.robot_marker);
  for (const Polygon& o : occluders) paint.fill(paint.poly(subdivided(o, 0.01)), grey(90));
  return c;
}

void CameraRenderer::render(const SceneView& v, double time, GrayImage& out,
                            const std::vector<Polygon>& occluders) {
  render_regions(v, time, out, occluders, {{0, 0, def_.width, def_.height}});
}

void CameraRenderer::render_regions(const SceneView& v, double time, GrayImage& out,
                                    const std::vector<Polygon>& occluders,
                                    const std::vector<PixelRect>& regions) {
  const size_t n = static_cast<size_t>(def_.width) * def_.height;
  if (out.width != def_.width || out.height != def_.height || out.pixels.size() != n) {
    out.width = def_.width;
    out.height = def_.height;
    out.pixels.assign(n, 60);
  }
  out.time = time;
  const int pad = def_.blur > 0.0 ? static_cast<int>(std::ceil(3.0 * def_.blur)) + 1 : 0;
  cv::Mat dst(def_.height, def_.width, CV_8U, out.pixels.data());
  for (PixelRect r : regions) {
    // Clip, and render a border for the blur to read.
    const PixelRect want{std::clamp(r.x0, 0, def_.width), std::clamp(r.y0, 0, def_.height),
                         std::clamp(r.x1, 0, def_.width), std::clamp(r.y1, 0, def_.height)};
    if (want.empty()) continue;
    const PixelRect w{std::max(0, want.x0 - pad), std::max(0, want.y0 - pad),
                      std::min(def_.width, want.x1 + pad), std::min(def_.height, want.y1 + pad)};
    const draw::Canvas canvas = draw(v, occluders, w);
    draw::draw_hard(canvas, mats_->big);
    cv::Mat g_big(canvas.height, canvas.width, CV_8U, mats_->big.data()), g, f;
    cv::resize(g_big, g, cv::Size(w.x1 - w.x0, w.y1 - w.y0), 0, 0, cv::INTER_AREA);
    if (def_.blur > 0.0) cv::GaussianBlur(g, g, cv::Size(0, 0), def_.blur);
    // Lighting and sensor noise in float, vectorised by OpenCV; the noise generator is seeded.
    const cv::Rect inner(want.x0 - w.x0, want.y0 - w.y0, want.x1 - want.x0, want.y1 - want.y0);
    g(inner).convertTo(f, CV_32F);
    cv::multiply(f, mats_->gain(cv::Rect(want.x0, want.y0, inner.width, inner.height)), f);
    if (def_.noise > 0.0) {
      mats_->noise.create(f.size(), CV_32F);
      mats_->rng.fill(mats_->noise, cv::RNG::NORMAL, 0.0, def_.noise);
      f += mats_->noise;
    }
    cv::Mat target = dst(cv::Rect(want.x0, want.y0, inner.width, inner.height));
    f.convertTo(target, CV_8U);  // rounds and saturates
  }
}

SimCamera::SimCamera(const World& world, const CameraDef& def, Vec2 goal, uint64_t seed)
    : world_(world), renderer_(def), goal_(goal) {
  renderer_.set_seed(seed);
}

std::optional<SimCamera::Exposure> SimCamera::expose(double now) {
  // Expose the world as it is now; deliver the newest exposure at least `latency` old.
  Exposure e{world_.time(), make_world_view(world_), {}};
  e.view.activity.has_goal = true;
  e.view.activity.goal = goal_;
  for (const auto& [p, until] : occluders_)
    if (now < until) e.occluders.push_back(p);
  queue_.push_back(std::move(e));
  const double latency = renderer_.def().latency;
  std::optional<Exposure> due;
  while (!queue_.empty() && queue_.front().time <= now - latency + 1e-9) {
    due = std::move(queue_.front());
    queue_.pop_front();
  }
  return due;
}

bool SimCamera::grab(double now, GrayImage& out) {
  // The image is drawn on delivery, from the exposure's snapshot, so that only the regions the
  // tracker will read need drawing.
  std::optional<Exposure> due = expose(now);
  if (!due) return false;
  last_ = std::move(*due);
  if (use_regions_ && !regions_.empty()) {
    renderer_.render_regions(last_.view, last_.time, out, last_.occluders, regions_);
    frame_whole_ = false;
  } else {
    renderer_.render(last_.view, last_.time, out, last_.occluders);
    frame_whole_ = true;
  }
  return true;
}

void SimCamera::complete(GrayImage& frame) {
  if (frame_whole_) return;
  renderer_.render(last_.view, last_.time, frame, last_.occluders);
  frame_whole_ = true;
}

CameraRig make_camera_rig(const SceneDef& scene, const ObjectDef& object, const StartPose& start,
                          uint64_t seed, const CameraTrackerOptions& options) {
  const RigSeeds seeds = split_rig_seed(seed, scene.tracking.noise_stream);  // as Rig's own
  WorldOptions wo;
  wo.seed = seeds.world;
  auto world = std::make_unique<World>(scene, object, start, wo);
  auto camera = std::make_unique<SimCamera>(*world, scene.camera, scene.goal, seeds.tracker);
  SimCamera* cam = camera.get();
  CameraTrackerOptions o = options;
  o.detector.family = scene.camera.family;
  auto tracker = std::make_unique<AprilTagTracker>(
      std::move(camera), cam->model(),
      MarkerIds{scene.robot.marker_id, object.marker.id, scene.goal_marker_id}, o);
  AprilTagTracker* tr = tracker.get();
  tr->set_goal_mover([cam](Vec2 g) { cam->set_goal(g); });
  CameraRig r;
  r.rig = std::make_unique<Rig>(std::move(world), std::move(tracker));
  r.tracker = tr;
  r.camera = cam;
  return r;
}

}  // namespace pushbench::camera
