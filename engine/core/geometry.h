// Plane geometry used everywhere: 2-D vectors and rigid poses (SI units).
#pragma once

#include <cmath>
#include <numbers>

namespace pushbench {

inline constexpr double kPi = std::numbers::pi;

/// A point or vector in a plane frame (m, or m/s for velocities).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr bool operator==(const Vec2&) const = default;
};

constexpr Vec2 operator*(double s, Vec2 v) { return v * s; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z component of the 3-D cross product.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
/// w x r for an angular velocity w (rad/s) about z.
constexpr Vec2 cross(double w, Vec2 r) { return {-w * r.y, w * r.x}; }
constexpr Vec2 perp(Vec2 v) { return {-v.y, v.x}; }
inline double norm(Vec2 v) { return std::hypot(v.x, v.y); }
inline Vec2 normalized(Vec2 v) {
  const double n = norm(v);
  return n > 0.0 ? v / n : Vec2{};
}
inline Vec2 rotate(Vec2 v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// Wraps an angle to (-pi, pi] (rad).
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}
inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

/// Rigid pose of frame B in frame A (X_AB): position (m) and heading (rad).
struct Pose2 {
  Vec2 p;            // origin of B in A (m)
  double theta = 0;  // rotation of B relative to A (rad)

  /// Maps a point given in B to A.
  Vec2 transform(Vec2 q_B) const { return p + rotate(q_B, theta); }
  /// Maps a point given in A to B.
  Vec2 inverse_transform(Vec2 q_A) const { return rotate(q_A - p, -theta); }
  /// X_AC = X_AB * X_BC.
  Pose2 operator*(const Pose2& X_BC) const {
    return {transform(X_BC.p), wrap_angle(theta + X_BC.theta)};
  }
  Pose2 inverse() const { return {rotate(-p, -theta), wrap_angle(-theta)}; }
};

}  // namespace pushbench
