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

std::vector<PanelAction> Panels::build(const PanelModel& m, int width, int height, double ui,
                                       std::vector<PanelRect>* rects) {
  std::vector<PanelAction> out;
  const float pw = static_cast<float>(kWidth * ui);
  ImGui::SetNextWindowPos(ImVec2(width - pw, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(pw, static_cast<float>(height)), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.96f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::Begin("pushbench workbench", nullptr, flags);
  if (rects) rects->push_back({"panel", width - pw, 0, pw, static_cast<float>(height)});
  const bool idle = m.job == "idle";
  const float full = ImGui::GetContentRegionAvail().x;
  const float half = 0.5f * (full - ImGui::GetStyle().ItemSpacing.x);

  // Job controls.
  ImGui::Text("Job: %s", idle ? "idle" : m.job.c_str());
  if (!idle) {
    ImGui::SameLine();
    ImGui::TextDisabled("#%ld %s", m.job_id, m.phase.c_str());
  }
  ImGui::ProgressBar(static_cast<float>(std::clamp(m.progress, 0.0, 1.0)), ImVec2(full, 0));
  rect_of(rects, "progress");
  ImGui::BeginDisabled(!idle);
  if (button("Collect", "collect", half, rects)) out.push_back({"collect"});
  ImGui::SameLine();
  if (button("Evaluate", "evaluate", half, rects)) out.push_back({"evaluate"});
  if (button("Deliver", "deliver", half, rects)) out.push_back({"deliver"});
  ImGui::SameLine();
  if (button("Reset", "reset", half, rects)) out.push_back({"reset"});
  ImGui::EndDisabled();
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.15f, 0.15f, 1));
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.88f, 0.22f, 0.2f, 1));
  if (button("STOP", "stop", full, rects)) out.push_back({"stop"});
  ImGui::PopStyleColor(2);
  if (m.has_goal && m.has_goal_heading)
    ImGui::Text("goal (%.3f, %.3f) m, %.0f deg", m.goal_x, m.goal_y, m.goal_heading);
  else if (m.has_goal)
    ImGui::Text("goal (%.3f, %.3f) m", m.goal_x, m.goal_y);

  // Regression and speed.
  ImGui::Separator();
  ImGui::TextUnformatted("Regression (next delivery)");
  if (!editing_) {
    k_ = m.k;
    kw_cm_ = static_cast<float>(m.kw * 100.0);
    offset_cm_ = static_cast<float>(m.offset * 100.0);
    speed_ = static_cast<float>(m.speed);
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
    PanelAction a{"params"};
    a.k = k_;
    a.kw = kw_cm_ / 100.0;
    a.offset = std::max(0.0f, offset_cm_) / 100.0;
    a.speed = speed_;
    out.push_back(a);
  }

  // Object and scene pickers.
  ImGui::Separator();
  ImGui::BeginDisabled(!idle);
  ImGui::PushItemWidth(full * 0.62f);
  auto picker = [&](const char* label, const char* id, const std::string& now,
                    const std::vector<std::string>& all, const char* command) {
    if (ImGui::BeginCombo(label, now.c_str())) {
      for (const std::string& name : all)
        if (ImGui::Selectable(name.c_str(), name == now) && name != now)
          out.push_back({command, name});
      ImGui::EndCombo();
    }
    rect_of(rects, id);
  };
  picker("object", "object", m.object, m.objects, "object");
  picker("scene", "scene", m.scene, m.scenes, "scene");
  ImGui::PopItemWidth();
  ImGui::EndDisabled();

  // Tracking health.
  ImGui::Separator();
  ImGui::Text("Tracking (%s)", m.tracker.c_str());
  ImGui::TextColored(health_colour(m.robot_age < 0.1), "robot  %s %4.0f ms",
                     m.robot_fresh ? "fresh" : "stale", m.robot_age * 1000.0);
  ImGui::TextColored(health_colour(m.object_age < 0.1), "object %s %4.0f ms",
                     m.object_fresh ? "fresh" : "stale", m.object_age * 1000.0);
  ImGui::Text("rejections %ld, deadman stops %ld", m.rejections, m.deadman_stops);
  ImGui::Text("sim %.1f s, late ticks %ld", m.sim_time, m.deadline_misses);

  // Collection.
  ImGui::Separator();
  ImGui::Text("Strategy: %d samples (%d initial)", m.samples, m.initial);
  const float collected =
      m.collect_target > 0 ? std::min(1.0f, float(m.initial) / m.collect_target) : 0.0f;
  char label[64];
  std::snprintf(label, sizeof label, "%d / %d initial", m.initial, m.collect_target);
  ImGui::ProgressBar(collected, ImVec2(full, 0),
                     m.collect_target > 0 ? label : "no collection yet");
  rect_of(rects, "collection");
  std::snprintf(label, sizeof label, "success, %d queries (%d in a row)", m.queries, m.in_a_row);
  static const float kNone[1] = {0.0f};
  ImGui::PlotLines("##curve", m.curve.empty() ? kNone : m.curve.data(),
                   static_cast<int>(m.curve.size()), 0, label, 0.0f, 1.0f,
                   ImVec2(full, 70.0f * static_cast<float>(ui)));
  rect_of(rects, "curve");
  ImGui::End();
  return out;
}

}  // namespace pushbench::render
