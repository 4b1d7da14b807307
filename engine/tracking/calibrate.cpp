#include "engine/tracking/calibrate.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

#include "engine/core/error.h"
#include "engine/scene/assets.h"

namespace pushbench {

namespace {

/// Board marker corners on the table, in the library's corner order (see marker_pose).
std::array<Vec2, 4> corners_of(const KnownMarker& m) {
  const double h = 0.5 * m.size;
  const Pose2 X{m.at, m.angle};
  return {X.transform({-h, -h}), X.transform({h, -h}), X.transform({h, h}), X.transform({-h, h})};
}

}  // namespace

std::vector<KnownMarker> load_board(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": invalid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("markers") || !j["markers"].is_array())
    throw InputError(path + ": a board is {\"markers\": [{\"id\": n, \"at\": [x, y]}, ...]}");
  std::vector<KnownMarker> out;
  std::map<int, int> seen;
  for (size_t i = 0; i < j["markers"].size(); ++i) {
    const auto& m = j["markers"][i];
    const std::string where = path + ": markers[" + std::to_string(i) + "]";
    try {
      KnownMarker k;
      k.id = m.at("id").get<int>();
      k.at = {m.at("at").at(0).get<double>(), m.at("at").at(1).get<double>()};
      k.angle = m.value("angle", 0.0);
      k.size = m.value("size", 0.05);
      if (!(k.size > 0.0)) throw InputError(where + ": size: must be positive (m)");
      if (seen[k.id]++) throw InputError(where + ": id " + std::to_string(k.id) + " appears twice");
      out.push_back(k);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  return out;
}

std::vector<KnownMarker> default_board(Vec2 t) {
  const double x = 0.5 * t.x - 0.15, y = 0.5 * t.y - 0.15;
  std::vector<KnownMarker> b;
  const Vec2 at[8] = {{-x, -y}, {0, -y}, {x, -y}, {x, 0}, {x, y}, {0, y}, {-x, y}, {-x, 0}};
  for (int i = 0; i < 8; ++i) b.push_back({10 + i, at[i], 0.0, 0.05});
  return b;
}

CalibrationFit calibrate(const std::vector<TagDetection>& dets, const std::vector<KnownMarker>& board,
                         const CameraModel& intrinsics) {
  std::vector<Vec2> table, px;
  std::string missing;
  int used = 0;
  for (const KnownMarker& k : board) {
    const TagDetection* d = nullptr;
    for (const auto& t : dets)
      if (t.id == k.id) d = &t;
    if (!d) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(k.id);
      continue;
    }
    const auto c = corners_of(k);
    for (int i = 0; i < 4; ++i) {
      table.push_back(c[i]);
      px.push_back(intrinsics.undistort(d->corners[i]));
    }
    ++used;
  }
  if (used < 4)
    throw InputError("calibration: found " + std::to_string(used) + " board markers, need 4 (missing: " + missing + ")");
  CalibrationFit f;
  f.model = intrinsics;
  f.model.H = fit_homography(table, px);
  f.markers_used = used;
  double se = 0.0;
  for (size_t i = 0; i < table.size(); ++i) {
    const Vec2 e = f.model.project(table[i]) - intrinsics.distort(px[i]);
    se += dot(e, e);
  }
  f.rms_px = std::sqrt(se / table.size());
  return f;
}

}  // namespace pushbench
