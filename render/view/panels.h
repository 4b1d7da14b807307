// The workbench's ImGui panels, drawn into the streamed frames: job controls, the regression's
// parameters, speed, object and scene pickers, tracking health, collection progress and the
// success-rate curve. The session's published state in, the commands the operator clicked out:
// the same commands the page's buttons send.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/api/commands.h"

namespace pushbench::render {

/// The asset names the pickers offer.
struct PanelPickers {
  std::vector<std::string> objects, scenes;
};

/// A widget's place in the frame (px), so that a page or a test can find it.
struct PanelRect {
  std::string id;  // "panel" (the whole window), "stop", "collect", ...
  float x = 0, y = 0, w = 0, h = 0;
};

/// The sliders' values while the operator edits them: kept while a slider is held, refreshed from
/// the session's state otherwise.
struct PanelEdits {
  int k = 5;
  float kw_cm = 1.8f, offset_cm = 0.0f;  // cm
  float speed = 1.0f;                    // simulated s per wall s
  bool editing = false;
};

class Panels {
 public:
  /// Width of the panel column at UI scale 1 (px).
  static constexpr int kWidth = 300;
  /// Builds the widgets of the session's state `s` for a frame of `width` x `height` px; call
  /// inside Rasterizer::draw's widget callback. Returns what the operator clicked as the commands
  /// the page's buttons send (source "panel"); `rects` gets where the widgets are.
  std::vector<Command> build(const SessionState& s, const PanelPickers& pickers, int width,
                             int height, double ui, std::vector<PanelRect>* rects);

 private:
  PanelEdits edits_;
};

}  // namespace pushbench::render
