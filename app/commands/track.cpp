// pushbench track: the camera tracker on its own. On still images it prints each detection's
// ID and corners (pixels); on a camera or video (--camera) the marker poses per frame, on the
// table when a calibration is given.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/jobs.h"
#include "camera/sim_camera.h"
#include "camera/video_source.h"
#include "engine/core/atomic_file.h"
#include "engine/scene/assets.h"
#include "engine/tracking/apriltag_tracker.h"
#include "engine/tracking/calibrate.h"
#include "engine/tracking/camera_model.h"
#include "engine/tracking/tag_detector.h"
#include "media/image_io.h"

namespace pushbench::app {

namespace {

struct TrackOptions {
  std::vector<std::string> images;
  std::string camera;
  std::string calibration;
  std::string family = "tag36h11";
  float decimate = 1.0f;
  long max_frames = 0;
  bool json = false;
  std::string ids;  // "R,O,G": run the in-loop camera tracker for these robot, object, goal IDs
};

// Keys in the documented order: id, family, corners, margin (then pose, with a calibration).
using ojson = nlohmann::ordered_json;

ojson detection_json(const TagDetection& d, const CameraModel* model) {
  ojson corners = ojson::array();
  for (Vec2 c : d.corners) corners.push_back({c.x, c.y});
  ojson j;
  j["id"] = d.id;
  j["family"] = d.family;
  j["corners"] = corners;
  j["margin"] = d.margin;
  if (model) {
    const Pose2 p = marker_pose(*model, d.corners);
    j["pose"] = {{"x", p.p.x}, {"y", p.p.y}, {"theta", p.theta}};
  }
  return j;
}

/// Frames must have the size the calibration was made for; throws InputError naming the file.
void check_frame_size(const std::string& calibration, const CameraModel& model,
                      const GrayImage& frame, bool camera) {
  if (frame.width != model.width || frame.height != model.height)
    throw InputError(calibration + ": calibrated for " + std::to_string(model.width) + "x" +
                     std::to_string(model.height) + " px, the frames are " +
                     std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     (camera ? " (the camera does not give the calibrated size)" : ""));
}

/// A live camera's rows go out as they come, not when a buffer fills: a reader follows along.
void flush_output() {
  std::cout.flush();
  std::fflush(stdout);
}

/// A camera never ends: a stream that stops before --frames is a failure (unplugged, a driver
/// error), reported as such. A file just ends.
int end_of_stream(const TrackOptions& o, bool camera, long n) {
  if (n == 0) throw InputError(o.camera + ": no frames could be read");
  if (camera && (o.max_frames <= 0 || n < o.max_frames)) {
    spdlog::error("{}: the camera stopped delivering frames after {} frame{}", o.camera, n,
                  n == 1 ? "" : "s");
    return kJobFailed;
  }
  spdlog::info("{} frames", n);
  return kOk;
}

/// "R,O,G" -> marker IDs; throws InputError naming --ids.
MarkerIds parse_ids(const std::string& text) {
  int v[3];
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d%c", &v[0], &v[1], &v[2], &tail) != 3 || v[0] < 0 ||
      v[1] < 0 || v[2] < 0)
    throw InputError("--ids: expected three marker IDs ROBOT,OBJECT,GOAL (e.g. 0,1,2), got '" +
                     text + "'");
  if (v[0] == v[1] || v[0] == v[2] || v[1] == v[2])
    throw InputError("--ids: the three marker IDs must differ, got '" + text + "'");
  return {v[0], v[1], v[2]};
}

/// The camera tracker of the closed loop (regions, rejections, freshness) on a camera or video:
/// the robot, object and goal poses per frame, as deliver --track-log writes them.
int run_tracker(const TrackOptions& o, const CameraModel& model) {
  const MarkerIds ids = parse_ids(o.ids);
  auto source = std::make_unique<camera::VideoSource>(o.camera, model.width, model.height);
  const double fps = source->fps() > 0.0 ? source->fps() : 30.0;
  const bool camera = !source->is_file();
  CameraTrackerOptions topt;
  topt.detector.family = o.family;
  topt.detector.decimate = o.decimate;
  AprilTagTracker tracker(std::move(source), model, ids, topt);
  if (!o.json) std::printf("%s", track_log_header());
  long n = 0;
  for (; o.max_frames <= 0 || n < o.max_frames; ++n) {
    const long before = tracker.stats().frames;
    const TrackedState s = tracker.update(n / fps);
    if (tracker.stats().frames == before) break;  // the end of the stream
    check_frame_size(o.calibration, model, tracker.last_frame(), camera);
    if (o.json) {
      ojson j;
      j["frame"] = n;
      j["time"] = s.time;
      j["robot"] = {
          {"x", s.X_WR.p.x}, {"y", s.X_WR.p.y}, {"theta", s.X_WR.theta}, {"fresh", s.robot_fresh}};
      j["object"] = {
          {"x", s.X_WO.p.x}, {"y", s.X_WO.p.y}, {"theta", s.X_WO.theta}, {"fresh", s.object_fresh}};
      j["goal"] = {{"x", s.p_WG.x}, {"y", s.p_WG.y}, {"fresh", s.goal_fresh}};
      std::cout << j.dump() << "\n";
    } else {
      std::printf("%s", track_log_line(n, s).c_str());
    }
    if (camera) flush_output();
  }
  const CameraTrackerStats& st = tracker.stats();
  if (n > 0)
    spdlog::info(
        "robot seen in {} frames, object in {}, goal in {}; {} full-frame searches, {} region "
        "detections; "
        "rejected {} weak, {} duplicated, {} jumps",
        st.seen[0], st.seen[1], st.seen[2], st.full_frame_detections, st.region_detections,
        st.rejected_margin, st.rejected_duplicate, st.rejected_jump);
  return end_of_stream(o, camera, n);
}

int run_track(const TrackOptions& o) {
  if (o.images.empty() == o.camera.empty())
    throw InputError("give image files, or --camera SOURCE (not both)");
  if (!o.ids.empty() && (o.camera.empty() || o.calibration.empty()))
    throw InputError("--ids: needs --camera SOURCE and --calibration FILE (poses on the table)");
  DetectorOptions dopt;
  dopt.family = o.family;
  dopt.decimate = o.decimate;
  TagDetector detector(dopt);
  std::unique_ptr<CameraModel> model;
  if (!o.calibration.empty())
    model = std::make_unique<CameraModel>(load_calibration(o.calibration));
  if (!o.images.empty()) {
    for (const std::string& path : o.images) {
      const GrayImage img = camera::read_gray(path);
      const auto found = detector.detect(img);
      if (o.json) {
        ojson j;
        j["detections"] = ojson::array();
        for (const auto& d : found) j["detections"].push_back(detection_json(d, model.get()));
        std::cout << j.dump() << "\n";
      } else {
        std::printf("%s: %zu detections\n", path.c_str(), found.size());
        for (const auto& d : found)
          std::printf(
              "  id %d %s margin %.1f corners (%.2f, %.2f) (%.2f, %.2f) (%.2f, %.2f) (%.2f, "
              "%.2f)\n",
              d.id, d.family.c_str(), d.margin, d.corners[0].x, d.corners[0].y, d.corners[1].x,
              d.corners[1].y, d.corners[2].x, d.corners[2].y, d.corners[3].x, d.corners[3].y);
      }
    }
    return kOk;
  }
  if (!o.ids.empty()) return run_tracker(o, *model);
  camera::VideoSource source(o.camera, model ? model->width : 0, model ? model->height : 0);
  if (!o.json) std::printf(model ? "frame,time,id,x,y,theta\n" : "frame,time,id,u,v,margin\n");
  GrayImage frame;
  long n = 0;
  for (; (o.max_frames <= 0 || n < o.max_frames) && source.grab(0.0, frame); ++n) {
    if (model) check_frame_size(o.calibration, *model, frame, !source.is_file());
    const auto found = detector.detect(frame);
    if (o.json) {
      ojson j;
      j["frame"] = n;
      j["time"] = frame.time;
      j["detections"] = ojson::array();
      for (const auto& d : found) j["detections"].push_back(detection_json(d, model.get()));
      std::cout << j.dump() << "\n";
    } else {
      for (const auto& d : found) {
        if (model) {
          const Pose2 p = marker_pose(*model, d.corners);
          std::printf("%ld,%.4f,%d,%.5f,%.5f,%.5f\n", n, frame.time, d.id, p.p.x, p.p.y, p.theta);
        } else {
          std::printf("%ld,%.4f,%d,%.2f,%.2f,%.1f\n", n, frame.time, d.id, d.centre.x, d.centre.y,
                      d.margin);
        }
      }
    }
    if (!source.is_file()) flush_output();
  }
  return end_of_stream(o, !source.is_file(), n);
}

struct CalibrateOptions {
  std::string scene = "default";
  std::string object = "L-shape";
  std::string out;
  std::string frame;
  std::string image;
  std::string board;
  bool exact = false;
  bool keep_distortion = false;
};

int run_calibrate(const CalibrateOptions& o) {
  if (o.out.empty()) throw InputError("--out: required");
  if (o.exact == !o.image.empty())
    throw InputError("give --exact (the simulated camera) or --image FRAME (a board)");
  if (!o.image.empty()) {
    // The scene's camera block gives the image size, focal length and principal point (and the
    // distortion to start from); the table homography and the distortion are fitted to the board.
    const SceneDef scene = load_scene(resolve_asset(o.scene, "scenes"));
    const std::vector<KnownMarker> board =
        o.board.empty() ? default_board(scene.table_size) : load_board(o.board);
    const GrayImage img = camera::read_gray(o.image);
    CameraModel intrinsics = ceiling_camera(scene.camera);
    if (img.width != intrinsics.width || img.height != intrinsics.height)
      throw InputError(o.image + ": " + std::to_string(img.width) + "x" +
                       std::to_string(img.height) + " px, but scene " + scene.name +
                       "'s camera is " + std::to_string(intrinsics.width) + "x" +
                       std::to_string(intrinsics.height));
    DetectorOptions dopt;
    dopt.family = scene.camera.family;
    TagDetector det(dopt);
    const CalibrationFit fit =
        calibrate(det.detect(img), board, intrinsics, !o.keep_distortion, scene.table_size);
    write_file_atomically(o.out, calibration_json(fit.model));
    std::printf(
        "wrote %s: %d board markers, corner reprojection error %.3f px rms, distortion k1 %.4f k2 "
        "%.4f (%s)\n",
        o.out.c_str(), fit.markers_used, fit.rms_px, fit.model.k1, fit.model.k2,
        o.keep_distortion ? "the scene's"
                          : ("fitted, +-" + fmt::format("{:.2f}", fit.distortion_sd_px) +
                             " px at the table's corners")
                                .c_str());
    if (!o.keep_distortion && fit.distortion_sd_px > 1.0)
      spdlog::warn(
          "this board leaves the distortion uncertain by {:.1f} px at the table's corners: use a "
          "board that "
          "spans the view, check its marker positions, or keep the scene's distortion "
          "(--keep-distortion)",
          fit.distortion_sd_px);
    return kOk;
  }
  const SceneDef scene = load_scene(resolve_asset(o.scene, "scenes"));
  write_file_atomically(o.out, calibration_json(ceiling_camera(scene.camera)));
  std::printf("wrote %s (exact calibration of scene %s's simulated camera)\n", o.out.c_str(),
              scene.name.c_str());
  if (!o.frame.empty()) {
    // One simulated camera frame of the scene's default start: markers at known places.
    const ObjectDef object = load_object(resolve_asset(o.object, "objects"));
    World world(scene, object, scene.start);
    SceneView v = make_world_view(world);
    for (const KnownMarker& k : default_board(scene.table_size))
      v.markers.push_back({k.id, {k.at, k.angle}, k.size});
    v.activity.has_goal = true;
    v.activity.goal = scene.goal;
    camera::CameraRenderer cam(scene.camera);
    GrayImage g;
    cam.render(v, 0.0, g);
    media::write_png(o.frame, media::to_image(g));
    std::printf("wrote %s (simulated camera frame, %d x %d px)\n", o.frame.c_str(), g.width,
                g.height);
  }
  return kOk;
}

}  // namespace

void register_track(CLI::App& app, Action& action) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* c =
      app.add_subcommand("track",
                         "AprilTag detections on still images (ID, corners in pixels), or marker "
                         "poses per frame from --camera /dev/videoN or a video file.");
  c->add_option("images", o->images, "Image files");
  c->add_option(
      "--camera", o->camera,
      "Camera device (/dev/videoN or N; asked for the calibration's frame size) or video file");
  c->add_option("--calibration", o->calibration,
                "Calibration JSON: poses on the table instead of pixels");
  c->add_option("--family", o->family, "AprilTag family")->capture_default_str();
  c->add_option("--decimate", o->decimate, "quad_decimate: >1 is faster, less precise")
      ->capture_default_str();
  c->add_option("--frames", o->max_frames, "Stop after this many frames (0 = all)");
  add_json_flag(c, o->json, "JSON lines instead of text/CSV");
  c->add_option("--ids", o->ids,
                "ROBOT,OBJECT,GOAL marker IDs: with --camera and --calibration, run the closed "
                "loop's tracker (regions, rejections) and print the three poses per frame");
  c->callback([o, &action] { action = [o] { return run_track(*o); }; });
  auto k = std::make_shared<CalibrateOptions>();
  CLI::App* cal = app.add_subcommand(
      "calibrate", "Write a camera calibration (intrinsics, distortion, table homography).");
  cal->add_option("--scene", k->scene, "Scene whose simulated camera to calibrate")
      ->capture_default_str();
  cal->add_flag("--exact", k->exact, "The simulated camera's exact calibration");
  cal->add_option("--out", k->out, "Calibration JSON to write")->required();
  cal->add_option("--frame", k->frame,
                  "With --exact: also write a simulated camera frame (PNG) of the scene's "
                  "default start, with the default board (IDs 10-17)");
  cal->add_option(
      "--image", k->image,
      "Calibrate from this frame of a board: fits the table homography and the "
      "radial distortion (image size, focal length, principal point from --scene's camera)");
  cal->add_flag("--keep-distortion", k->keep_distortion,
                "With --image: keep --scene's k1, k2 instead of fitting them");
  cal->add_option("--board", k->board,
                  "Board JSON {\"markers\": [{\"id\", \"at\": [x, y], \"angle\", \"size\"}]}; "
                  "default: IDs 10-17, 5 cm, 15 cm inside the table's edge");
  add_object_option(cal, k->object, false, "Object in that frame");
  cal->callback([k, &action] { action = [k] { return run_calibrate(*k); }; });
}

}  // namespace pushbench::app
