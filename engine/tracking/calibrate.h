// Calibration of a camera over the table from one frame showing markers at known places.
#pragma once

#include <string>
#include <vector>

#include "engine/tracking/camera_model.h"
#include "engine/tracking/tag_detector.h"

namespace pushbench {

/// A marker of a calibration board: where it lies on the table.
struct KnownMarker {
  int id = -1;
  Vec2 at;             // centre, W (m)
  double angle = 0;    // heading, W (rad)
  double size = 0.05;  // side of the black square (m)
};

/// Board file (JSON): {"markers": [{"id": 10, "at": [x, y], "angle": a, "size": s}, ...]}.
std::vector<KnownMarker> load_board(const std::string& path);
/// The same from text; `path` names it in messages. Throws InputError.
std::vector<KnownMarker> parse_board(const std::string& text, const std::string& path);
/// Eight 5 cm markers (IDs 10-17) around the table's edge, 15 cm in from it.
std::vector<KnownMarker> default_board(Vec2 table_size);

struct CalibrationFit {
  CameraModel model;
  int markers_used = 0;
  double rms_px = 0.0;  // corner reprojection error (px)
  int iterations = 0;   // of the distortion fit
  // Standard error of the fitted distortion's displacement (px) at the farthest corner of the
  // table in view (of the image, without a table size), from the fit's covariance: large when
  // the board does not span the view or is not where it is said to be. 0 when kept.
  double distortion_sd_px = 0.0;
};
/// Fits the table homography from the corners of every board marker detected (at least 4
/// markers), then, with `fit_distortion`, the homography and the radial distortion k1, k2
/// together by Levenberg-Marquardt on the corners' reprojection error. `intrinsics` gives the
/// image size, focal lengths and principal point (kept: for a camera looking down on a plane
/// the focal length only scales k1, k2) and the distortion to start from or to keep. Throws
/// InputError when fewer than 4 board markers are found, naming the ones missing.
CalibrationFit calibrate(const std::vector<TagDetection>& detections,
                         const std::vector<KnownMarker>& board, const CameraModel& intrinsics,
                         bool fit_distortion = true, Vec2 table_size = {0, 0});

}  // namespace pushbench
