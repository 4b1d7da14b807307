// What a pushing strategy covers: where round the object the robot stood, which way
// it pushed, and which way the object went, all in the object's marker frame O.
//
// The learner never sees the outline, so "where it stood" is the angle of the robot's centre
// round the marker (the contact lies on that side); "which way it pushed" is the push's
// direction against the line from the robot to the marker (0 = straight at the marker), over
// the collection's spin range; "which way the object went" is the angle of s.
#pragma once

#include <string>
#include <vector>

#include "engine/strategy/sample.h"

namespace pushbench {

struct CoverageParams {
  int contact_bins = 12;        // bins of the stance angle round the marker (30 deg each)
  int direction_bins = 3;       // bins of the push direction against the line to the marker
  double max_direction = 1.05;  // the direction bins span +-this (rad); wider is clamped
  int motion_bins = 12;         // bins of the object motion's direction (30 deg each)
};

/// Sample counts per bin. Index a control bin (stance x push direction) as
/// contact * direction_bins + direction.
struct Coverage {
  CoverageParams params;
  int samples = 0;
  std::vector<int> control;         // contact_bins x direction_bins
  std::vector<int> motion;          // motion_bins
  std::vector<int> contact_motion;  // contact_bins x motion_bins (which way each stance moved it)

  explicit Coverage(const CoverageParams& p = {});
  void add(const PushSample& s);

  int contact_bin(Vec2 p_O) const;              // the bin of a stance p (m, O)
  int direction_bin(Vec2 p_O, Vec2 r_O) const;  // of a push r (m, O) from p
  int motion_bin(Vec2 s_O) const;               // of an object motion s (m, O)
  double contact_centre(int bin) const;         // rad, O
  double direction_centre(int bin) const;       // rad, 0 = at the marker
  double direction_width() const;               // rad

  double control_filled() const;  // share of control bins holding a sample (0..1)
  double motion_filled() const;   // share of motion bins holding a sample (0..1)
  int control_min() const;
  int control_max() const;
  /// One line for logs and summaries: bins filled, fewest and most samples per bin.
  std::string summary() const;
  /// A text map: a row per stance bin (its angle), a column per push direction, the counts.
  std::string text_map() const;
};

Coverage coverage_of(const std::vector<PushSample>& samples, const CoverageParams& p = {});

}  // namespace pushbench
