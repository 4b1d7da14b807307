// A table that is not the simulated one: the object's physics changed after its
// strategy was learned: ground and contact friction scaled, the centre of mass moved. The
// learner is not told; only the simulated object changes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/scene/object_def.h"

namespace pushbench {

struct Perturbation {
  double ground = 1.0;              // factor on the object-table friction coefficient
  double contact = 1.0;             // factor on the robot-object friction coefficient
  double com_shift = 0.0;           // how far the centre of mass moves (m)
  std::optional<double> com_angle;  // which way, body frame (rad); none: drawn from the seed
  bool empty() const { return ground == 1.0 && contact == 1.0 && com_shift == 0.0; }
};

/// Parses "ground=0.7,contact=2,com=0.02" (com=D@ANGLE_DEG gives the direction); every key at
/// most once. Throws InputError naming `flag` and the bad part.
Perturbation parse_perturbation(const std::string& text, const std::string& flag = "--perturb");

/// The object with the change applied. The centre of mass moves by adding one dense disc inside
/// the outline on the ray from the centre of mass along the direction (as far out as it fits),
/// its density found by bisection so that the centre of mass moves `com_shift` within 0.2 mm;
/// the mass stays. `description` (optional) receives one line saying what changed and which
/// way, for the log. Throws InputError when the shift cannot be reached inside the outline.
ObjectDef perturbed_object(const ObjectDef& object, const Perturbation& p, uint64_t seed,
                           std::string* description = nullptr);

}  // namespace pushbench
