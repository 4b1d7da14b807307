#include "engine/tracking/calibrate.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/core/limits.h"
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

std::vector<KnownMarker> parse_board(const std::string& text, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of range (1e309)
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
      const auto& id = m.at("id");
      if (!id.is_number_integer() || id.get<long long>() < 0 || id.get<long long>() > 32767)
        throw InputError(where + ": id: must be an integer in [0, 32767]");
      k.id = id.get<int>();
      k.at = {m.at("at").at(0).get<double>(), m.at("at").at(1).get<double>()};
      k.angle = m.value("angle", 0.0);
      k.size = m.value("size", 0.05);
      if (!(norm(k.at) <= kMaxTableDiagonal))
        throw InputError(where + ": at: must lie within " + std::to_string(kMaxTableDiagonal) +
                         " m of the table's centre");
      if (!(std::abs(k.angle) <= 6.3))
        throw InputError(where + ": angle: must be in [-6.3, 6.3] rad");
      if (!(k.size > 0.0 && k.size <= 1.0)) throw InputError(where + ": size: must be in (0, 1] m");
      if (seen[k.id]++) throw InputError(where + ": id " + std::to_string(k.id) + " appears twice");
      out.push_back(k);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  return out;
}

std::vector<KnownMarker> load_board(const std::string& path) {
  return parse_board(read_text_file(path), path);
}

std::vector<KnownMarker> default_board(Vec2 t) {
  const double x = 0.5 * t.x - 0.15, y = 0.5 * t.y - 0.15;
  std::vector<KnownMarker> b;
  const Vec2 at[8] = {{-x, -y}, {0, -y}, {x, -y}, {x, 0}, {x, y}, {0, y}, {-x, y}, {-x, 0}};
  for (int i = 0; i < 8; ++i) b.push_back({10 + i, at[i], 0.0, 0.05});
  return b;
}

namespace {

double rms(const CameraModel& m, const std::vector<Vec2>& table, const std::vector<Vec2>& seen) {
  double se = 0.0;
  for (size_t i = 0; i < table.size(); ++i) {
    const Vec2 e = m.project(table[i]) - seen[i];
    se += dot(e, e);
  }
  return std::sqrt(se / table.size());
}

/// The distortion fit's least-squares problem: the parameters H (H[8] fixed at 1) and k1, k2 of a
/// camera model, and the board corners' distorted reprojection against where they were seen.
class DistortionProblem {
 public:
  static constexpr int kP = 10;
  using Params = Eigen::Matrix<double, kP, 1>;

  DistortionProblem(const CameraModel& m, const std::vector<Vec2>& table,
                    const std::vector<Vec2>& seen)
      : base_(m), table_(table), seen_(seen), n_(static_cast<int>(table.size())) {}

  static Params get(const CameraModel& c) {
    Params x;
    for (int i = 0; i < 8; ++i) x[i] = c.H[i];
    x[8] = c.k1;
    x[9] = c.k2;
    return x;
  }
  /// The model with parameters `x` (the rest as the model the fit started from).
  CameraModel model(const Params& x) const {
    CameraModel c = base_;
    for (int i = 0; i < 8; ++i) c.H[i] = x[i];
    c.k1 = x[8];
    c.k2 = x[9];
    return c;
  }
  Eigen::VectorXd residuals(const CameraModel& c) const {
    Eigen::VectorXd r(2 * n_);
    for (int i = 0; i < n_; ++i) {
      const Vec2 e = c.project(table_[i]) - seen_[i];
      r[2 * i] = e.x;
      r[2 * i + 1] = e.y;
    }
    return r;
  }
  /// Central differences: a small problem (10 parameters, 8 residuals per marker).
  Eigen::MatrixXd jacobian(const Params& x) const {
    Eigen::MatrixXd J(2 * n_, kP);
    for (int j = 0; j < kP; ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(x[j]));
      Params xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      J.col(j) = (residuals(model(xp)) - residuals(model(xm))) / (2.0 * h);
    }
    return J;
  }
  /// How well the board pins the distortion down: the standard error, from the fit's covariance
  /// s^2 (J^T J)^-1, of the distortion's displacement at the table's farthest corner in the image
  /// (or the image's corner, if the table reaches past it), in px, for the fitted model `m` (its
  /// parameters `x`, its squared residuals `cost`).
  double corner_uncertainty(const CameraModel& m, const Params& x, double cost,
                            Vec2 table_size) const {
    const Eigen::MatrixXd J = jacobian(x);
    const int dof = 2 * n_ - kP;
    if (dof <= 0) return std::numeric_limits<double>::infinity();
    const Eigen::Matrix<double, kP, kP> A = J.transpose() * J;
    const Eigen::Matrix<double, kP, kP> cov =
        (cost / dof) * A.completeOrthogonalDecomposition().pseudoInverse();
    double rn = std::hypot(std::max(m.cx, m.width - m.cx), std::max(m.cy, m.height - m.cy)) / m.fx;
    if (table_size.x > 0.0 && table_size.y > 0.0) {
      double rt = 0.0;  // normalised radius of the table's corners (undistorted)
      for (const Vec2 s : {Vec2{1, 1}, Vec2{1, -1}, Vec2{-1, 1}, Vec2{-1, -1}}) {
        const Vec2 u = m.project_undistorted({0.5 * s.x * table_size.x, 0.5 * s.y * table_size.y});
        rt = std::max(rt, std::hypot((u.x - m.cx) / m.fx, (u.y - m.cy) / m.fy));
      }
      rn = std::min(rn, rt);
    }
    const Eigen::Vector2d g(m.fx * rn * rn * rn, m.fx * std::pow(rn, 5));  // d(shift px)/d(k1, k2)
    const double var = g.dot(cov.block<2, 2>(8, 8) * g);
    return std::sqrt(std::max(0.0, var));
  }

 private:
  const CameraModel base_;  // fx, fy, cx, cy, the image's size
  const std::vector<Vec2>& table_;
  const std::vector<Vec2>& seen_;
  const int n_;
};

/// Levenberg-Marquardt over H (H[8] fixed at 1) and k1, k2: the distorted reprojection of the
/// board corners against where they were seen. Returns the iterations; `corner_sd` gets
/// corner_uncertainty at the fit (px).
int fit_distortion(CameraModel& m, const std::vector<Vec2>& table, const std::vector<Vec2>& seen,
                   Vec2 table_size, double& corner_sd) {
  using Params = DistortionProblem::Params;
  constexpr int kP = DistortionProblem::kP;
  for (double& h : m.H) h /= m.H[8];
  const DistortionProblem problem(m, table, seen);
  Params x = DistortionProblem::get(m);
  Eigen::VectorXd r = problem.residuals(m);
  double cost = r.squaredNorm(), lambda = 1e-3;
  int it = 0;
  bool converged = false;
  for (; it < 100 && !converged; ++it) {
    const Eigen::MatrixXd J = problem.jacobian(x);
    const Eigen::Matrix<double, kP, kP> A = J.transpose() * J;
    const Params g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, kP, kP> D = A;
      D.diagonal() += lambda * A.diagonal();
      const Params dx = D.ldlt().solve(-g);
      const CameraModel c = problem.model(x + dx);
      const Eigen::VectorXd rn = problem.residuals(c);
      if (rn.squaredNorm() < cost) {
        const double gain = cost - rn.squaredNorm();
        x += dx;
        m = c;
        r = rn;
        cost = rn.squaredNorm();
        lambda = std::max(1e-9, lambda * 0.3);
        improved = true;
        converged = gain < 1e-12 * (1.0 + cost);
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  corner_sd = problem.corner_uncertainty(m, x, cost, table_size);
  return it;
}

}  // namespace

CalibrationFit calibrate(const std::vector<TagDetection>& dets,
                         const std::vector<KnownMarker>& board, const CameraModel& intrinsics,
                         bool distortion, Vec2 table_size) {
  std::vector<Vec2> table, px, seen;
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
      seen.push_back(d->corners[i]);
    }
    ++used;
  }
  if (used < 4)
    throw InputError("calibration: found " + std::to_string(used) +
                     " board markers, need 4 (missing: " + missing + ")");
  CalibrationFit f;
  f.model = intrinsics;
  f.model.H = fit_homography(table, px);
  f.markers_used = used;
  if (distortion)
    f.iterations = fit_distortion(f.model, table, seen, table_size, f.distortion_sd_px);
  f.rms_px = rms(f.model, table, seen);
  return f;
}

}  // namespace pushbench
