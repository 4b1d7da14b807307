#include "engine/tracking/camera_model.h"

#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/scene/assets.h"
#include "engine/tracking/frame.h"

namespace pushbench {

namespace {

Vec2 map_point(const std::array<double, 9>& H, Vec2 p) {
  const double w = H[6] * p.x + H[7] * p.y + H[8];
  return {(H[0] * p.x + H[1] * p.y + H[2]) / w, (H[3] * p.x + H[4] * p.y + H[5]) / w};
}

std::array<double, 9> inverse(const std::array<double, 9>& H) {
  Eigen::Matrix3d m;
  m << H[0], H[1], H[2], H[3], H[4], H[5], H[6], H[7], H[8];
  const Eigen::Matrix3d i = m.inverse();
  return {i(0, 0), i(0, 1), i(0, 2), i(1, 0), i(1, 1), i(1, 2), i(2, 0), i(2, 1), i(2, 2)};
}

}  // namespace

Vec2 CameraModel::distort(Vec2 px) const {
  const double x = (px.x - cx) / fx, y = (px.y - cy) / fy, r2 = x * x + y * y;
  const double f = 1.0 + k1 * r2 + k2 * r2 * r2;
  return {cx + fx * x * f, cy + fy * y * f};
}

Vec2 CameraModel::undistort(Vec2 px) const {
  // Fixed-point iteration: converges in a few steps for webcam-sized distortion.
  const double xd = (px.x - cx) / fx, yd = (px.y - cy) / fy;
  double x = xd, y = yd;
  for (int i = 0; i < 8; ++i) {
    const double r2 = x * x + y * y, f = 1.0 + k1 * r2 + k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  return {cx + fx * x, cy + fy * y};
}

Vec2 CameraModel::project(Vec2 p_W) const { return distort(map_point(H, p_W)); }

Vec2 CameraModel::project_undistorted(Vec2 p_W) const { return map_point(H, p_W); }

Vec2 CameraModel::unproject(Vec2 px) const { return map_point(inverse(H), undistort(px)); }

CameraModel ceiling_camera(const CameraDef& c) {
  CameraModel m;
  m.width = c.width;
  m.height = c.height;
  m.cx = 0.5 * c.width;
  m.cy = 0.5 * c.height;
  m.fx = m.fy = 0.5 * c.width / std::tan(0.5 * deg2rad(c.fov_deg));
  m.k1 = c.k1;
  m.k2 = c.k2;
  // Looking down: table x is image right, table y is image up (pixel rows grow downward).
  m.H = {m.fx / c.height_m, 0.0, m.cx, 0.0, -m.fy / c.height_m, m.cy, 0.0, 0.0, 1.0};
  return m;
}

std::string calibration_json(const CameraModel& m) {
  nlohmann::json j = {{"width", m.width}, {"height", m.height}, {"fx", m.fx},
                      {"fy", m.fy},       {"cx", m.cx},         {"cy", m.cy},
                      {"k1", m.k1},       {"k2", m.k2},         {"H", m.H}};
  return j.dump(2) + "\n";
}

CameraModel parse_calibration(const std::string& text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of range (1e309)
    throw InputError(file + ": invalid JSON: " + e.what());
  }
  if (!j.is_object()) throw InputError(file + ": a calibration is a JSON object");
  CameraModel m;
  auto num = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number())
      throw InputError(file + ": " + key + ": missing or not a number");
    const double v = j[key].get<double>();
    if (!std::isfinite(v)) throw InputError(file + ": " + key + ": not finite");
    return v;
  };
  // Checked before any cast: a double out of an int's range is undefined behaviour.
  auto pixels = [&](const char* key) {
    const double v = num(key);
    if (!(v == std::floor(v) && v >= kMinFrameSide && v <= kMaxFrameSide))
      throw InputError(file + ": " + key + ": must be whole pixels in [" +
                       std::to_string(kMinFrameSide) + ", " + std::to_string(kMaxFrameSide) + "]");
    return static_cast<int>(v);
  };
  auto within = [&](const char* key, double lo, double hi, const char* unit) {
    const double v = num(key);
    if (!(v >= lo && v <= hi))
      throw InputError(file + ": " + key + ": must be in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "] " + unit);
    return v;
  };
  m.width = pixels("width");
  m.height = pixels("height");
  m.fx = num("fx");
  m.fy = num("fy");
  if (!(m.fx > 0 && m.fy > 0 && m.fx <= 1e6 && m.fy <= 1e6))
    throw InputError(file + ": fx, fy: must be in (0, 1e6] px");
  m.cx = within("cx", -1e6, 1e6, "px");
  m.cy = within("cy", -1e6, 1e6, "px");
  m.k1 = within("k1", -10.0, 10.0, "");
  m.k2 = within("k2", -10.0, 10.0, "");
  if (!j.contains("H") || !j["H"].is_array() || j["H"].size() != 9)
    throw InputError(file + ": H: must be an array of 9 numbers (row-major 3x3)");
  for (int i = 0; i < 9; ++i) {
    if (!j["H"][i].is_number())
      throw InputError(file + ": H[" + std::to_string(i) + "]: not a number");
    m.H[i] = j["H"][i].get<double>();
    if (!std::isfinite(m.H[i]))
      throw InputError(file + ": H[" + std::to_string(i) + "]: not finite");
  }
  Eigen::Matrix3d h;
  h << m.H[0], m.H[1], m.H[2], m.H[3], m.H[4], m.H[5], m.H[6], m.H[7], m.H[8];
  if (!(std::abs(h.determinant()) > 1e-12)) throw InputError(file + ": H: singular homography");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "width" && it.key() != "height" && it.key() != "fx" && it.key() != "fy" &&
        it.key() != "cx" && it.key() != "cy" && it.key() != "k1" && it.key() != "k2" &&
        it.key() != "H")
      throw InputError(file + ": " + it.key() + ": unknown key");
  return m;
}

CameraModel load_calibration(const std::string& path) {
  return parse_calibration(read_text_file(path), path);
}

std::array<double, 9> fit_homography(const std::vector<Vec2>& table, const std::vector<Vec2>& px) {
  if (table.size() != px.size() || table.size() < 4)
    throw InputError("homography: needs at least 4 point pairs, got " +
                     std::to_string(std::min(table.size(), px.size())));
  // Hartley normalisation of both point sets.
  auto norm_of = [](const std::vector<Vec2>& ps) {
    Vec2 c;
    for (Vec2 p : ps) c += p;
    c = c / static_cast<double>(ps.size());
    double d = 0.0;
    for (Vec2 p : ps) d += pushbench::norm(p - c);
    d /= static_cast<double>(ps.size());
    const double s = d > 0 ? std::sqrt(2.0) / d : 1.0;
    Eigen::Matrix3d T;
    T << s, 0, -s * c.x, 0, s, -s * c.y, 0, 0, 1;
    return T;
  };
  const Eigen::Matrix3d Ta = norm_of(table), Tb = norm_of(px);
  Eigen::MatrixXd A(2 * table.size(), 9);
  for (size_t i = 0; i < table.size(); ++i) {
    const Eigen::Vector3d a = Ta * Eigen::Vector3d(table[i].x, table[i].y, 1.0);
    const Eigen::Vector3d b = Tb * Eigen::Vector3d(px[i].x, px[i].y, 1.0);
    A.row(2 * i) << -a.x(), -a.y(), -1, 0, 0, 0, b.x() * a.x(), b.x() * a.y(), b.x();
    A.row(2 * i + 1) << 0, 0, 0, -a.x(), -a.y(), -1, b.y() * a.x(), b.y() * a.y(), b.y();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto sv = svd.singularValues();
  if (sv(7) < 1e-9 * sv(0))
    throw InputError("homography: the points are degenerate (collinear or repeated)");
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  Eigen::Matrix3d H = Tb.inverse() * Hn * Ta;
  H /= H(2, 2);
  return {H(0, 0), H(0, 1), H(0, 2), H(1, 0), H(1, 1), H(1, 2), H(2, 0), H(2, 1), H(2, 2)};
}

}  // namespace pushbench
