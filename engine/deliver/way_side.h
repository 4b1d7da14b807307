// Which side of each obstacle a way passes (its homotopy class among them), how to keep a new
// way on the same sides, and a delivery's progress along its way.
#pragma once

#include <string>
#include <vector>

#include "engine/core/polygon.h"

namespace pushbench {

/// A point inside `obstacle` (its centroid, or where that lies outside it a point of it inside):
/// what a way's side of it is measured about.
Vec2 interior_point(const Polygon& obstacle);

/// The obstacles (their indices) that two ways with the same ends pass on different sides: those
/// about whose interior point the loop `a` then `b` backwards winds.
std::vector<int> sides_changed(const std::vector<Vec2>& a, const std::vector<Vec2>& b,
                               const std::vector<Polygon>& obstacles);

/// Thin strips from each obstacle to the table's edge that `way` does not cross, nor come within
/// `margin` (m) of: a way from its start to its end whose marker keeps out of them passes every
/// obstacle on the side `way` does (with every obstacle tied to the edge, the free table left is
/// simply connected). Each strip runs from the obstacle's interior point the shortest of 16
/// directions that keeps the margin; an obstacle with none gets no strip. Strips are `width` (m)
/// wide, counter-clockwise.
std::vector<Polygon> side_barriers(const std::vector<Vec2>& way,
                                   const std::vector<Polygon>& obstacles, Vec2 table_size,
                                   double margin = 0.08, double width = 0.03);

/// "left" or "right": the side of `way` (travelled from its start) that `p` lies on, at the
/// way's nearest point.
std::string side_of(const std::vector<Vec2>& way, Vec2 p);

/// A delivery's progress along its way: the arc length still to go from where the marker
/// projects onto it (and its distance off it), the least it has been, and when that last fell by
/// `gain` (m). Stalled once it has not for `window` (s).
class WayProgress {
 public:
  WayProgress(double window, double gain) : window_(window), gain_(gain) {}
  /// A new way to follow (W, m): what is still to go is measured along it from now on; `fresh`
  /// (a way on other sides of the obstacles) starts the least anew from it.
  void follow(const std::vector<Vec2>& way, bool fresh, double time);
  /// The marker at `p` (W, m) at `time` (s): true when nothing was gained for the window.
  bool stalled(double time, Vec2 p);
  double to_go() const { return to_go_; }        // m, at the last sample
  double least() const { return least_; }        // m
  double since() const { return since_; }        // s, when the least last fell by `gain`
  double way_length() const { return length_; }  // m
  double longest() const { return longest_; }    // s, the longest it has gone without a gain

 private:
  double window_, gain_;  // s, m
  std::vector<Vec2> way_;
  double length_ = 0.0, to_go_ = 0.0, least_ = 0.0, since_ = 0.0, longest_ = 0.0;
  bool started_ = false;
};

}  // namespace pushbench
