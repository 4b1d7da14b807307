#include "render/view/panels.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "engine/api/params.h"

namespace pushbench::render {

namespace {

void rect_of(std::vector<PanelRect>* rects, const char* id) {
  if (!rects) return;
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  rects->push_back({id, a.x, a.y, b.x - a.x, b.y - a.y});
}

bool button(const char* label, const char* id, float width, std::vector<PanelRect>* rects) {
  const bool pressed = ImGui::Button(label, ImVec2(width, 0));
  rect_of(rects, id);
  return pressed;
}

ImVec4 health_colour(bool ok) {
  return ok ? ImVec4(0.35f, 0.85f, 0.4f, 1) : ImVec4(0.95f, 0.35f, 0.3f, 1);
}

/// One build of the panels: the commands clicked so far, where widgets are, the column's widths.
struct Build {
  std::vector<Command>& out;
  std::vector<PanelRect>* rects;
  float full = 0, half = 0;  // px: the column's width, and half of it less the spacing

  /// What the page's button of the same name would send.
  Command& command(Command::Kind kind) {
    Command c;
    c.kind = kind;
    c.source = "panel";
    out.push_back(c);
    return out.back();
  }
  bool button(const char* label, const char* id, float width) {
    return pushbench::render::button(label, id, width, rects);
  }
};

void job_controls(const SessionState& s, Build& b) {
  const bool idle = s.job == "idle";
  ImGui::Text("Job: %s", idle ? "idle" : s.job.c_str());
  if (!idle) {
    ImGui::SameLine();
    ImGui::TextDisabled("#%ld %s", s.job_id, s.phase.c_str());
  }
  ImGui::ProgressBar(static_cast<float>(std::clamp(s.progress, 0.0, 1.0)), ImVec2(b.full, 0));
  rect_of(b.rects, "progress");
  ImGui::BeginDisabled(!idle);
  for (const bool evaluate : {false, true}) {
    if (evaluate) ImGui::SameLine();
    if (b.button(evaluate ? "Evaluate" : "Collect", evaluate ? "evaluate" : "collect", b.half)) {
      Command& c = b.command(Command::Kind::kCollect);
      c.samples = std::max(400, s.initial);
      c.evaluate = evaluate;
    }
  }
  if (b.button("Deliver", "deliver", b.half)) {
    Command& c = b.command(Command::Kind::kDeliver);
    c.goal = s.has_goal ? s.goal : s.default_goal;
    if (s.has_goal) c.goal_heading = s.goal_heading;
  }
  ImGui::SameLine();
  if (b.button("Reset", "reset", b.half)) b.command(Command::Kind::kReset);
  ImGui::EndDisabled();
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.15f, 0.15f, 1));
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.88f, 0.22f, 0.2f, 1));
  if (b.button("STOP", "stop", b.full)) b.command(Command::Kind::kStop);
  ImGui::PopStyleColor(2);
  if (s.has_goal && s.goal_heading)
    ImGui::Text("goal (%.3f, %.3f) m, %.0f deg", s.goal.x, s.goal.y, rad2deg(*s.goal_heading));
  else if (s.has_goal)
    ImGui::Text("goal (%.3f, %.3f) m", s.goal.x, s.goal.y);
}

void pickers(const SessionState& s, const PanelPickers& p, Build& b) {
  ImGui::BeginDisabled(s.job != "idle");
  ImGui::PushItemWidth(b.full * 0.62f);
  auto picker = [&](const char* label, const char* id, const std::string& now,
                    const std::vector<std::string>& all, Command::Kind kind) {
    if (ImGui::BeginCombo(label, now.c_str())) {
      for (const std::string& name : all)
        if (ImGui::Selectable(name.c_str(), name == now) && name != now)
          b.command(kind).name = name;
      ImGui::EndCombo();
    }
    rect_of(b.rects, id);
  };
  picker("object", "object", s.object, p.objects, Command::Kind::kObject);
  picker("scene", "scene", s.scene, p.scenes, Command::Kind::kScene);
  ImGui::PopItemWidth();
  ImGui::EndDisabled();
}

void tracking_health(const SessionState& s) {
  ImGui::Text("Tracking (%s)", s.tracker.c_str());
  const TrackingHealth& h = s.tracking;
  ImGui::TextColored(health_colour(h.robot_age < 0.1), "robot  %s %4.0f ms",
                     h.robot_fresh ? "fresh" : "stale", h.robot_age * 1000.0);
  ImGui::TextColored(health_colour(h.object_age < 0.1), "object %s %4.0f ms",
                     h.object_fresh ? "fresh" : "stale", h.object_age * 1000.0);
  ImGui::Text("rejections %ld, deadman stops %ld", h.rejections, h.deadman_stops);
  ImGui::Text("sim %.1f s, late ticks %ld", s.sim_time, s.deadline_misses);
}

void collection(const SessionState& s, double ui, Build& b) {
  ImGui::Text("Strategy: %d samples (%d initial)", s.samples, s.initial);
  const float collected =
      s.collect_target > 0 ? std::min(1.0f, float(s.initial) / s.collect_target) : 0.0f;
  char label[64];
  std::snprintf(label, sizeof label, "%d / %d initial", s.initial, s.collect_target);
  ImGui::ProgressBar(collected, ImVec2(b.full, 0),
                     s.collect_target > 0 ? label : "no collection yet");
  rect_of(b.rects, "collection");
  std::snprintf(label, sizeof label, "success, %d queries (%d in a row)", s.queries, s.in_a_row);
  static const float kNone[1] = {0.0f};
  ImGui::PlotLines("##curve", s.success_curve.empty() ? kNone : s.success_curve.data(),
                   static_cast<int>(s.success_curve.size()), 0, label, 0.0f, 1.0f,
                   ImVec2(b.full, 70.0f * static_cast<float>(ui)));
  rect_of(b.rects, "curve");
}

/// The regression's and speed's sliders; a released slider sends the params command.
void regression(const SessionState& s, PanelEdits& e, Build& b) {
  ImGui::TextUnformatted("Regression (next delivery)");
  if (!e.editing) {
    e.k = s.k;
    e.kw_cm = static_cast<float>(s.kw * 100.0);
    e.offset_cm = static_cast<float>(s.offset * 100.0);
    e.speed = static_cast<float>(s.speed);
  }
  bool active = false, done = false;
  auto track = [&](const char* id) {
    rect_of(b.rects, id);
    active |= ImGui::IsItemActive();
    done |= ImGui::IsItemDeactivatedAfterEdit();
  };
  ImGui::PushItemWidth(b.full * 0.62f);
  ImGui::SliderInt("k", &e.k, static_cast<int>(param::kK.lo), static_cast<int>(param::kK.hi));
  track("k");
  ImGui::SliderFloat("Kw (cm)", &e.kw_cm, 0.2f, 10.0f, "%.1f");
  track("kw");
  ImGui::SliderFloat("offset (cm)", &e.offset_cm, 0.0f, 10.0f,
                     e.offset_cm <= 0.0f ? "auto" : "%.1f");
  track("offset");
  ImGui::SliderFloat("speed", &e.speed, 0.1f, 100.0f, "%.1fx", ImGuiSliderFlags_Logarithmic);
  track("speed");
  ImGui::PopItemWidth();
  e.editing = active;
  if (done) {
    Command& c = b.command(Command::Kind::kParams);
    c.k = e.k;
    c.kw = e.kw_cm / 100.0;
    c.offset = std::max(0.0f, e.offset_cm) / 100.0;
    c.speed = e.speed;
  }
}

}  // namespace

std::vector<Command> Panels::build(const SessionState& s, const PanelPickers& pickers_in, int width,
                                   int height, double ui, std::vector<PanelRect>* rects) {
  std::vector<Command> out;
  const float pw = static_cast<float>(kWidth * ui);
  ImGui::SetNextWindowPos(ImVec2(width - pw, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(pw, static_cast<float>(height)), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.96f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::Begin("pushbench workbench", nullptr, flags);
  if (rects) rects->push_back({"panel", width - pw, 0, pw, static_cast<float>(height)});
  Build b{out, rects};
  b.full = ImGui::GetContentRegionAvail().x;
  b.half = 0.5f * (b.full - ImGui::GetStyle().ItemSpacing.x);

  job_controls(s, b);
  ImGui::Separator();
  regression(s, edits_, b);
  ImGui::Separator();
  pickers(s, pickers_in, b);
  ImGui::Separator();
  tracking_health(s);
  ImGui::Separator();
  collection(s, ui, b);
  ImGui::End();
  return out;
}

}  // namespace pushbench::render
