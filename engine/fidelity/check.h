// The fidelity check: the canonical pushes in pushbench's physics against the quasi-static
// oracle, row by row, with the bounds each must keep (5 % of the oracle's rotation on sticking
// pushes, sticking or sliding as the oracle says, 1 mm of drift, 5 degrees of motion cone).
#pragma once

#include <string>
#include <vector>

#include "engine/fidelity/pushes.h"

namespace pushbench {

/// A contact that slides by less than this share of the pusher's travel counts as stuck: a round
/// pusher on a turning object rolls a little along the face (2 cm at 2 rad/m and 5 cm radius is
/// about 2 mm, 0.1 of the travel).
inline constexpr double kStuckSlip = 0.15;

/// How far a rotation rate is from the oracle's: absolute (rad/m) where the oracle's is under
/// 0.1 rad/m (a relative error of near nothing means nothing), relative otherwise.
struct RotationError {
  double value = 0.0;     // rad/m when absolute, a fraction otherwise
  bool absolute = false;  // the oracle's rate is under 0.1 rad/m
  /// Within the bound: under 0.05 rad/m absolute, at most 5 % relative.
  bool within() const { return absolute ? value < 0.05 : value <= 0.05; }
};
RotationError rotation_error(double oracle, double measured);

/// How a check runs its pushes.
struct FidelityPushes {
  double speed = 0.05;  // m/s
  // The oracle's rotation is instantaneous: measured over 5 mm after contact, where the contact
  // has not yet moved along a curved outline (the disk 3 cm off: 2.5 % at 5 mm, 5.0 % at 1 cm,
  // 9.6 % at 2 cm). Sliding needs some travel to show: the cone is found over 2 cm.
  double distance = 0.005;      // m
  double cone_distance = 0.02;  // m
};

/// One canonical push against the oracle.
struct PushCheck {
  CanonicalPush push;
  PushMotion oracle;
  PushRun run;
  bool sticking = false;  // pushbench's contact stuck (|slip| under kStuckSlip)
  RotationError error;
};

/// The box's motion cone at one offset: the oracle's edge against the push angle where
/// pushbench's contact starts to slide.
struct ConeCheck {
  double offset = 0.0;         // m along the face from its centre
  double oracle_deg = 0.0;     // deg
  double pushbench_deg = 0.0;  // deg
  double difference = 0.0;     // deg, pushbench's less the oracle's
};

struct FidelityCheck {
  std::vector<PushCheck> pushes;
  std::vector<ConeCheck> cones;            // empty without the box
  int sticking = 0;                        // pushes the oracle says stick
  int within = 0;                          // of those, within their rotation bound
  int agree = 0;                           // pushes sticking or sliding as the oracle says
  double worst_drift = 0.0;                // m
  double worst_cone = 0.0;                 // deg, |difference|
  double sim_time = 0.0, wall_time = 0.0;  // s, over the pushes (not the cones)
  /// Every bound kept: each sticking push within, drift under 1 mm, cones within 5 degrees.
  bool met() const { return within == sticking && worst_drift < 0.001 && worst_cone <= 5.0; }
};

/// Runs the canonical pushes of `objects` and the box's motion cone on `scene`.
FidelityCheck check_fidelity(const SceneDef& scene, const std::vector<ObjectDef>& objects,
                             const FidelityPushes& how);

}  // namespace pushbench
