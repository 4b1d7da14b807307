// Object asset definition (docs/DESIGN.md section 7): outline, mass distribution, friction, marker.
#pragma once

#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/geometry.h"
#include "engine/core/polygon.h"

namespace pushbench {

/// A disc of the footprint where the areal density is multiplied by `factor`.
struct MassRegion {
  Vec2 at;              // centre, body frame (m)
  double radius = 0.0;  // m
  double factor = 1.0;  // density multiplier (> 0)
};

/// The tracked marker; its pose is the object frame O.
struct MarkerDef {
  int id = 1;
  Vec2 at;             // centre, body frame (m)
  double angle = 0.0;  // heading in the body frame (rad)
  double size = 0.05;  // side of the square (m)
};

/// Everything the simulator needs to know about a flat object. The learner never reads it.
struct ObjectDef {
  std::string name;
  Polygon outline;     // body frame, counter-clockwise (m)
  double mass = 0.25;  // kg
  std::vector<MassRegion> mass_distribution;
  double ground_friction = 0.35;   // object-table Coulomb coefficient
  double contact_friction = 0.30;  // robot-object Coulomb coefficient
  MarkerDef marker;

  /// Pose of the marker frame O in the body frame B.
  Pose2 X_BO() const { return {marker.at, marker.angle}; }
  /// Areal density relative to the base density at a body-frame point (product of regions).
  double density_factor(Vec2 q_B) const;
  /// Radius of the bounding circle about the marker (m): what an operator measures and the
  /// learner is given (paper section III-A); the outline itself stays hidden from it.
  double marker_bounding_radius() const { return bounding_radius(outline, marker.at); }
  /// The outline in the marker frame O (m): what the planner is given.
  Polygon marker_footprint() const { return transformed(outline, X_BO().inverse()); }
};

/// A fingerprint of everything that makes the object push as it does (outline, mass and its
/// distribution, frictions, marker), as 16 hex digits: two objects of one name but other files
/// differ in it. The name is not part of it.
std::string fingerprint(const ObjectDef& def);

/// All problems of a definition; `file` prefixes each. Empty when valid.
std::vector<Problem> validate(const ObjectDef& def, const std::string& file);

/// Parses and validates an object from JSON text; throws InputError naming file, field, reason.
ObjectDef parse_object(const std::string& json_text, const std::string& file);
/// Reads, parses and validates an object file; throws InputError.
ObjectDef load_object(const std::string& path);

}  // namespace pushbench
