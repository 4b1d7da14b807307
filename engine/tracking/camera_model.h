// A camera over the table: the homography from table plane to undistorted pixels, and radial
// distortion about the principal point. It is the calibration the camera tracker reads poses
// through, and the model the simulated camera draws with.
#pragma once

#include <array>
#include <string>

#include "engine/core/geometry.h"
#include "engine/scene/scene_def.h"

namespace pushbench {

struct CameraModel {
  int width = 960, height = 720;                       // px
  double fx = 831.0, fy = 831.0;                       // focal lengths (px)
  double cx = 480.0, cy = 360.0;                       // principal point (px)
  double k1 = 0.0, k2 = 0.0;                           // radial distortion, normalised coordinates
  std::array<double, 9> H{1, 0, 0, 0, 1, 0, 0, 0, 1};  // table (m) -> undistorted px, row-major

  /// Table point (m) to distorted pixel.
  Vec2 project(Vec2 p_W) const;
  /// Table point (m) to undistorted pixel: the homography alone.
  Vec2 project_undistorted(Vec2 p_W) const;
  /// Distorted pixel to table point (m).
  Vec2 unproject(Vec2 px) const;
  /// Undistorted <-> distorted pixel.
  Vec2 distort(Vec2 px) const;
  Vec2 undistort(Vec2 px) const;
};

/// The exact model of the simulated ceiling camera: straight down from `camera.height_m` above
/// the table centre, horizontal field of view `camera.fov_deg`, square pixels.
CameraModel ceiling_camera(const CameraDef& camera);

/// Calibration file (JSON): {"width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "H": [9]}.
std::string calibration_json(const CameraModel& m);
/// Throws InputError naming the file and the field.
CameraModel load_calibration(const std::string& path);
CameraModel parse_calibration(const std::string& text, const std::string& file);

/// Homography from 4 or more point pairs (table m -> undistorted px), by DLT with
/// normalisation; throws InputError when the points are degenerate.
std::array<double, 9> fit_homography(const std::vector<Vec2>& table,
                                     const std::vector<Vec2>& pixels);

}  // namespace pushbench
