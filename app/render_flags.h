// The rendering flags every job shares (--frames, --video, --speed, --gl, ...), and the glue
// that records a Rig's ticks through a FrameRecorder.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "engine/control/rig.h"
#include "engine/experiment/experiment.h"
#include "render/view/recorder.h"

namespace pushbench::app {

struct RenderFlags {
  std::string frames;              // directory of PNG frames
  std::string video;               // .mp4 or .avi
  std::string codec;               // fourcc override
  std::string gl;                  // osmesa | egl ("" = $PUSHBENCH_GL or osmesa)
  double speed = 1.0;              // simulated s per video s
  int width = 1280, height = 720;  // px
};

/// Adds --frames/--video/--codec/--speed/--gl/--size to a subcommand. `per_trial`: the paths
/// name a directory where each trial gets its own file.
void add_render_flags(CLI::App* cmd, RenderFlags& flags, bool per_trial = false);

/// Recorder options for these flags; `video`/`frames` override the paths (per-trial outputs).
render::RecorderOptions recorder_options(const RenderFlags& f, const std::string& video,
                                         const std::string& frames);
render::RecorderOptions recorder_options(const RenderFlags& f);

/// Records every tick of `rig` into `rec` (tracked positions, frames of the workbench view).
void record_rig(Rig& rig, render::FrameRecorder& rec);

/// Per-trial recorders for `experiment` (--video DIR / --frames DIR), or an empty function
/// when no output was asked for. Creates the directories now, so bad paths fail up front.
std::function<std::unique_ptr<TrialObserver>(const TrialSpec&)> trial_recorders(
    const RenderFlags& f);

/// A rig for `tracker` ("truth" or "camera": AprilTag on simulated camera frames); throws
/// InputError for another name.
std::unique_ptr<Rig> make_rig(const std::string& tracker, const SceneDef& scene,
                              const ObjectDef& object, const StartPose& start, uint64_t seed);
/// Checks a --tracker value early; throws InputError naming the flag.
void check_tracker(const std::string& tracker);

/// The GL backend for --gl (or the environment).
render::GlBackend backend_of(const std::string& gl);

}  // namespace pushbench::app
