// Scene definition (docs/DESIGN.md section 7): table, robot, camera, tracking, goal, obstacles,
// starts.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/geometry.h"
#include "engine/core/polygon.h"

namespace pushbench {

/// The round differential-drive robot with a bumper.
struct RobotDef {
  double radius = 0.05;               // bumper radius (m)
  double mass = 10.0;                 // effective drive mass (kg); heavy so contacts barely slow it
  double max_speed = 0.05;            // coarse forward speed (m/s)
  double fine_speed = 0.01;           // fine-level forward speed (m/s)
  double max_turn_rate = 1.5;         // coarse spin rate (rad/s)
  double fine_turn_rate = 0.3;        // fine-level spin rate (rad/s)
  double actuation_noise = 0.0;       // relative sigma of wheel-speed noise per control tick
  double position_tolerance = 0.001;  // forward/backward stop tolerance (m)
  double angle_tolerance = 0.005;     // spin stop tolerance (rad)
  int marker_id = 0;
  double marker_size = 0.05;  // side of the robot's square marker (m)
};

/// Ceiling camera (used by the camera tracker; stored and validated here).
struct CameraDef {
  int width = 960;           // px
  int height = 720;          // px
  double fps = 30.0;         // Hz; also the control rate
  double height_m = 1.8;     // lens above the table (m): the view reaches 13 cm past a 1.3 m table
  double fov_deg = 60.0;     // horizontal field of view (deg)
  double latency = 0.030;    // frame delay (s)
  double noise = 1.0;        // sensor noise sigma (grey levels)
  double blur = 0.6;         // Gaussian blur sigma of the optics (px)
  double vignetting = 0.25;  // brightness lost at the image corners (fraction)
  double k1 = -0.03, k2 = 0.0;      // radial lens distortion (normalised image coordinates)
  std::string family = "tag36h11";  // AprilTag family of every marker
};

/// Truth tracker noise model.
struct TrackingDef {
  double position_noise = 0.0005;  // Gaussian sigma on positions (m)
  double heading_noise = 0.002;    // Gaussian sigma on headings (rad)
  double latency = 0.030;          // delay of reported poses (s)
  // Deadman (any tracker): stop the robot when no fresh robot or object pose has come for
  // `deadman_after`, and fail the query when none has come for `give_up_after` more.
  double deadman_after = 0.1;   // s
  double give_up_after = 10.0;  // s
  // 0: the tracker's noise (truth noise, camera sensor noise) comes from the trial's seed; others
  // give it another stream with the same starts and actuation noise, to see what a result owes to
  // it.
  int noise_stream = 0;  // stream number (>= 0)
};

/// A named start: object pose and robot position (robot faces the object unless heading given).
struct StartPose {
  Pose2 object;  // X_WB of the object body (m, rad)
  Vec2 robot;    // robot centre in W (m)
  double robot_heading = std::numeric_limits<double>::quiet_NaN();  // rad; NaN = face object
};

struct SceneDef {
  std::string name;
  Vec2 table_size{1.8, 1.3};  // virtual boundary, centred on W's origin (m)
  RobotDef robot;
  CameraDef camera;
  TrackingDef tracking;
  int goal_marker_id = 2;
  Vec2 goal{0.4, 0.2};                      // default goal (m)
  std::vector<Polygon> obstacles;           // static, CCW (m)
  StartPose start;                          // default start
  std::map<std::string, StartPose> starts;  // named starts ("A".."F")
  double time_step = 1.0 / 120.0;           // physics step (s)

  /// Physics steps per control tick (camera frame).
  int substeps() const;
  /// Physics steps per second (Hz), as strategies record it.
  long physics_rate() const;
  /// True when a point lies inside the table boundary.
  bool on_table(Vec2 p_W) const {
    return std::abs(p_W.x) <= 0.5 * table_size.x && std::abs(p_W.y) <= 0.5 * table_size.y;
  }
  /// How far a point lies inside the table boundary (m; negative outside).
  double inside_table(Vec2 p_W) const {
    return std::min(0.5 * table_size.x - std::abs(p_W.x), 0.5 * table_size.y - std::abs(p_W.y));
  }
  /// The start with this name; "" or "default" is the default start. Throws InputError.
  const StartPose& start_named(const std::string& name) const;
};

std::vector<Problem> validate(const SceneDef& def, const std::string& file);
SceneDef parse_scene(const std::string& json_text, const std::string& file);
SceneDef load_scene(const std::string& path);

/// The scene as JSON text that `parse_scene` reads back to the same definition: every field
/// written from the same key tables the reader uses, the named starts included. `description`
/// is the file's free text.
std::string scene_json_text(const SceneDef& def, const std::string& description);

}  // namespace pushbench
