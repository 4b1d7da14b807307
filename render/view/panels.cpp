#include "render/view/panels.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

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

}  // namespace

std::vector<Command> Panels::build(const SessionState& s, const PanelPickers& pickers, int width,
                                   int height, double ui, std::vector<PanelRect>* rects) {
  std::vector<Command> out;
  // What the page's button of the same name would send.
  auto command = [&](Command::Kind kind) -> Command& {
    Command c;
    c.kind = kind;
    c.source = "panel";
    out.push_back(c);
    return out.back();
  };
  const float pw = static_cast<float>(kWidth * ui);
  ImGui::SetNextWindowPos(ImVec2(width - pw, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(pw, static_cast<float>(height)), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.96f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::Begin("pushbench workbench", nullptr, flags);
  if (rects) rects->push_back({"panel", width - pw, 0, pw, static_cast<float>(height)});
  const bool idle = s.job == "idle";
  const float full = ImGui::GetContentRegionAvail().x;
  const float half = 0.5f * (full - ImGui::GetStyle().ItemSpacing.x);

  // Job controls.
  ImGui::Text("Job: %s", idle ? "idle" : s.job.c_str());
  if (!idle) {
    ImGui::SameLine();
    ImGui::TextDisabled("#%ld %s", s.job_id, s.phase.c_str());
  }
  ImGui::ProgressBar(static_cast<float>(std::clamp(s.progress, 0.0, 1.0)), ImVec2(full, 0));
  rect_of(rects, "progress");
  ImGui::BeginDisabled(!idle);
  for (const bool evaluate : {false, true}) {
    if (evaluate) ImGui::SameLine();
    if (button(evaluate ? "Evaluate" : "Collect", evaluate ? "evaluate" : "collect", half, rects)) {
      Command& c = command(Command::Kind::kCollect);
      c.samples = std::max(400, s.initial);
      c.evaluate = evaluate;
    }
  }
  if (button("Deliver", "deliver", half, rects)) {
    Command& c = command(Command::Kind::kDeliver);
    c.goal = s.has_goal ? s.goal : s.default_goal;
    if (s.has_goal) c.goal_heading = s.goal_heading;
  }
  ImGui::SameLine();
  if (button("Reset", "reset", half, rects)) command(Command::Kind::kReset);
  ImGui::EndDisabled();
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.15f, 0.15f, 1));
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.88f, 0.22f, 0.2f, 1));
  if (button("STOP", "stop", full, rects)) command(Command::Kind::kStop);
  ImGui::PopStyleColor(2);
  if (s.has_goal && s.goal_heading)
    ImGui::Text("goal (%.3f, %.3f) m, %.0f deg", s.goal.x, s.goal.y, rad2deg(*s.goal_heading));
  else if (s.has_goal)
    ImGui::Text("goal (%.3f, %.3f) m", s.goal.x, s.goal.y);

  // Regression and speed.
  ImGui::Separator();
  ImGui::TextUnformatted("Regression (next delivery)");
  if (!editing_) {
    k_ = s.k;
    kw_cm_ = static_cast<float>(s.kw * 100.0);
    offset_cm_ = static_cast<float>(s.offset * 100.0);
    speed_ = static_cast<float>(s.speed);
  }
  bool active = false, done = false;
  ImGui::PushItemWidth(full * 0.62f);
  ImGui::SliderInt("k", &k_, 1, 15);
  rect_of(rects, "k");
  active |= ImGui::IsItemActive();
  done |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SliderFloat("Kw (cm)", &kw_cm_, 0.2f, 10.0f, "%.1f");
  rect_of(rects, "kw");
  active |= ImGui::IsItemActive();
  done |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SliderFloat("offset (cm)", &offset_cm_, 0.0f, 10.0f, offset_cm_ <= 0.0f ? "auto" : "%.1f");
  rect_of(rects, "offset");
  active |= ImGui::IsItemActive();
  done |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::SliderFloat("speed", &speed_, 0.1f, 100.0f, "%.1fx", ImGuiSliderFlags_Logarithmic);
  rect_of(rects, "speed");
  active |= ImGui::IsItemActive();
  done |= ImGui::IsItemDeactivatedAfterEdit();
  ImGui::PopItemWidth();
  editing_ = active;
  if (done) {
    Command& c = command(Command::Kind::kParams);
    c.k = k_;
    c.kw = kw_cm_ / 100.0;
    c.offset = std::max(0.0f, offset_cm_) / 100.0;
    c.speed = speed_;
  }

  // Object and scene pickers.
  ImGui::Separator();
  ImGui::BeginDisabled(!idle);
  ImGui::PushItemWidth(full * 0.62f);
  auto picker = [&](const char* label, const char* id, const std::string& now,
                    const std::vector<std::string>& all, Command::Kind kind) {
    if (ImGui::BeginCombo(label, now.c_str())) {
      for (const std::string& name : all)
        if (ImGui::Selectable(name.c_str(), name == now) && name != now) command(kind).name = name;
      ImGui::EndCombo();
    }
    rect_of(rects, id);
  };
  picker("object", "object", s.object, pickers.objects, Command::Kind::kObject);
  picker("scene", "scene", s.scene, pickers.scenes, Command::Kind::kScene);
  ImGui::PopItemWidth();
  ImGui::EndDisabled();

  // Tracking health.
  ImGui::Separator();
  ImGui::Text("Tracking (%s)", s.tracker.c_str());
  const TrackingHealth& h = s.tracking;
  ImGui::TextColored(health_colour(h.robot_age < 0.1), "robot  %s %4.0f ms",
                     h.robot_fresh ? "fresh" : "stale", h.robot_age * 1000.0);
  ImGui::TextColored(health_colour(h.object_age < 0.1), "object %s %4.0f ms",
                     h.object_fresh ? "fresh" : "stale", h.object_age * 1000.0);
  ImGui::Text("rejections %ld, deadman stops %ld", h.rejections, h.deadman_stops);
  ImGui::Text("sim %.1f s, late ticks %ld", s.sim_time, s.deadline_misses);

  // Collection.
  ImGui::Separator();
  ImGui::Text("Strategy: %d samples (%d initial)", s.samples, s.initial);
  const float collected =
      s.collect_target > 0 ? std::min(1.0f, float(s.initial) / s.collect_target) : 0.0f;
  char label[64];
  std::snprintf(label, sizeof label, "%d / %d initial", s.initial, s.collect_target);
  ImGui::ProgressBar(collected, ImVec2(full, 0),
                     s.collect_target > 0 ? label : "no collection yet");
  rect_of(rects, "collection");
  std::snprintf(label, sizeof label, "success, %d queries (%d in a row)", s.queries, s.in_a_row);
  static const float kNone[1] = {0.0f};
  ImGui::PlotLines("##curve", s.success_curve.empty() ? kNone : s.success_curve.data(),
                   static_cast<int>(s.success_curve.size()), 0, label, 0.0f, 1.0f,
                   ImVec2(full, 70.0f * static_cast<float>(ui)));
  rect_of(rects, "curve");
  ImGui::End();
  return out;
}

}  // namespace pushbench::render
