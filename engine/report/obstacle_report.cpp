// The obstacle sweep's report: per scene the success per start and object, per method the
// outcomes, touching, re-plans, side changes and the paths and times per metre of the way; per
// family of generated layouts, and all together.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>

#include "engine/core/stats.h"
#include "engine/report/sweep_parts.h"
#include "engine/report/sweeps.h"

namespace pushbench {

using namespace report_detail;

namespace {
std::string method_title(const std::string& m) {
  return m == "planned" ? "planned" : m == "learned" ? "straight" : m;
}

/// The median of `v` with `digits` decimals, or "-" for none.
std::string median_text(const std::vector<double>& v, int digits) {
  return v.empty() ? "-" : fixed(quantile(v, 0.5), digits);
}

/// Per method of the trials `in` takes: outcomes, touching, time, pushes and re-plans.
Table obstacle_summary(const std::vector<TrialOutcome>& trials,
                       const std::function<bool(const TrialSpec&)>& in,
                       const std::vector<std::string>& methods) {
  Table table;
  table.header = {"method",
                  "trials",
                  "success %",
                  "worst cell %",
                  "success within 480 s %",
                  "touching % of successes",
                  "mean time of successes (s)",
                  "pushes",
                  "re-plans",
                  "side changes (median)",
                  "robot plans",
                  "object's path / way",
                  "robot's path / object's",
                  "time per metre of way (s/m)",
                  "outcomes other than success"};
  for (const auto& m : methods) {
    int n = 0, ok = 0, ok480 = 0, touching = 0, pushes = 0, replans = 0, robot_plans = 0;
    double time = 0.0;
    // Medians over the successes: how far the object and the robot went for the way (1), and
    // the time per metre of it (s/m).
    std::vector<double> object_per_way, robot_per_object, time_per_way, side_changes;
    std::map<std::string, int> other;
    std::map<std::pair<std::string, std::string>, std::pair<int, int>> cells;
    for (const auto& t : trials) {
      if (!in(t.spec) || t.spec.method != m) continue;
      ++n;
      side_changes.push_back(t.result.side_changes);
      auto& cell = cells[{t.spec.scene + "|" + t.spec.object, t.spec.start}];
      ++cell.second;
      pushes += t.result.pushes;
      replans += t.result.replans;
      robot_plans += t.result.robot_plans;
      if (t.result.success()) {
        ++ok;
        ++cell.first;
        time += t.result.time;
        ok480 += t.result.time <= 480.0;  // the paper's limit
        touching += t.result.touch_time > 0.0;
        const DeliveryResult& r = t.result;
        if (r.way_length > 0.0) {
          object_per_way.push_back(r.object_path / r.way_length);
          time_per_way.push_back(r.time / r.way_length);
        }
        if (r.object_path > 0.0) robot_per_object.push_back(r.robot_path / r.object_path);
      } else {
        ++other[outcome_name(t.result.outcome)];
      }
    }
    int worst = 100;
    for (const auto& [key, c] : cells)
      worst = std::min(worst, static_cast<int>(std::lround(100.0 * c.first / c.second)));
    std::string others;
    for (const auto& [name, number] : other)
      others += (others.empty() ? "" : ", ") + name + " " + std::to_string(number);
    table.rows.push_back({method_title(m), std::to_string(n), percent(ok, n), std::to_string(worst),
                          percent(ok480, n), percent(touching, ok), ok ? fixed(time / ok, 1) : "-",
                          fixed(n ? 1.0 * pushes / n : 0, 1), fixed(n ? 1.0 * replans / n : 0, 2),
                          median_text(side_changes, 0), fixed(n ? 1.0 * robot_plans / n : 0, 2),
                          median_text(object_per_way, 2), median_text(robot_per_object, 2),
                          median_text(time_per_way, 0), others.empty() ? "-" : others});
  }
  return table;
}
/// Goals drawn over the table, per scene and in all, one table per method: how many the rule
/// admitted (and why it refused the others), how many of those were delivered, without and with
/// a heading.
std::string goals_markdown(const std::vector<TrialOutcome>& trials,
                           const std::vector<std::string>& scenes,
                           const std::vector<std::string>& methods) {
  const char* reasons[] = {"off_table", "no_room", "object_blocked", "no_way"};
  std::string md = "### Goals drawn over the table\n\n";
  for (const auto& m : methods) {
    Table t;
    t.header = {"scene", "goals", "admitted %"};
    for (const char* r : reasons) t.header.push_back(std::string("refused: ") + r);
    t.header.insert(t.header.end(), {"delivered % of admitted", "without a heading",
                                     "with a heading", "time per metre of way (s/m)"});
    auto row = [&](const std::string& label, const std::function<bool(const TrialSpec&)>& in) {
      int n = 0, admitted = 0, ok = 0, plain = 0, plain_ok = 0, posed = 0, posed_ok = 0;
      std::map<std::string, int> refused;
      std::vector<double> per_way;
      for (const auto& x : trials) {
        if (!in(x.spec) || x.spec.method != m) continue;
        ++n;
        if (!x.result.refused.empty()) {
          ++refused[x.result.refused];
          continue;
        }
        ++admitted;
        const bool success = x.result.success();
        ok += success;
        (x.spec.heading ? posed : plain) += 1;
        (x.spec.heading ? posed_ok : plain_ok) += success;
        if (success && x.result.way_length > 0.0)
          per_way.push_back(x.result.time / x.result.way_length);
      }
      std::vector<std::string> r = {label, std::to_string(n), percent(admitted, n)};
      for (const char* reason : reasons) r.push_back(std::to_string(refused[reason]));
      r.insert(r.end(), {percent(ok, admitted), percent(plain_ok, plain), percent(posed_ok, posed),
                         median_text(per_way, 0)});
      t.rows.push_back(std::move(r));
    };
    for (const auto& sc : scenes)
      row(object_label(sc), [&](const TrialSpec& x) { return x.scene == sc; });
    if (scenes.size() > 1) row("all", [](const TrialSpec&) { return true; });
    md += "Method " + method_title(m) + ":\n\n" + markdown(t) + "\n";
  }
  return md;
}

/// True when some scene's trials have more than one goal: goals drawn over the table.
bool drawn_goals(const std::vector<TrialOutcome>& trials) {
  std::map<std::string, Vec2> first;
  for (const auto& t : trials) {
    const auto [it, fresh] = first.emplace(t.spec.scene, t.spec.goal);
    if (!fresh && norm(it->second - t.spec.goal) > 1e-12) return true;
  }
  return false;
}
}  // namespace

std::string obstacles_markdown(const std::vector<TrialOutcome>& all) {
  // The tables of the deliveries hold the goals that were run; those the rule refused are
  // counted in the goals' own table.
  std::vector<TrialOutcome> trials;
  for (const auto& t : all)
    if (t.result.refused.empty()) trials.push_back(t);
  const auto scenes = ordered(all, &TrialSpec::scene);
  const auto method_names = ordered(trials, &TrialSpec::method);
  std::vector<Method> methods;
  for (const auto& m : method_names) methods.push_back({m, method_title(m)});
  std::string md;
  for (const auto& sc : scenes) {
    md += "### " + sc + "\n\nSuccess (%) per start; per object: ";
    for (size_t i = 0; i < methods.size(); ++i) md += (i ? " | " : "") + methods[i].title;
    md += ".\n\n";
    md += markdown_blocks(
        per_start(trials, methods, "start", [&](const TrialSpec& x) { return x.scene == sc; }));
    md += markdown(obstacle_summary(
              trials, [&](const TrialSpec& x) { return x.scene == sc; }, method_names)) +
          "\n";
  }
  // Generated layouts (FAMILYSEED-NN) also per family, and all of them together.
  std::vector<std::string> families;
  for (const auto& sc : scenes)
    if (const std::string f = layout_family(object_label(sc));
        !f.empty() && std::find(families.begin(), families.end(), f) == families.end())
      families.push_back(f);
  if (scenes.size() > 1) {
    md += "### All layouts by family\n\n";
    for (const auto& f : families) {
      md += "#### " + f + "\n\n";
      md +=
          markdown(obstacle_summary(
              trials, [&](const TrialSpec& x) { return layout_family(object_label(x.scene)) == f; },
              method_names)) +
          "\n";
    }
    md += "#### all\n\n" +
          markdown(obstacle_summary(
              trials, [](const TrialSpec&) { return true; }, method_names)) +
          "\n";
  }
  if (drawn_goals(all)) md += goals_markdown(all, scenes, ordered(all, &TrialSpec::method));
  return md;
}

std::string layout_family(const std::string& scene) {
  // The name's letters before "<seed>-<index>", the generator's naming; "gen" is the mixed one.
  size_t i = 0;
  while (i < scene.size() && std::isalpha(static_cast<unsigned char>(scene[i]))) ++i;
  const size_t digits = i;
  while (i < scene.size() && std::isdigit(static_cast<unsigned char>(scene[i]))) ++i;
  if (digits == 0 || i == digits || i >= scene.size() || scene[i] != '-') return "";
  for (size_t j = i + 1; j < scene.size(); ++j)
    if (!std::isdigit(static_cast<unsigned char>(scene[j]))) return "";
  if (i + 1 == scene.size()) return "";
  const std::string prefix = scene.substr(0, digits);
  return prefix == "gen" ? "mixed" : prefix == "deadend" ? "dead-end" : prefix;
}

}  // namespace pushbench
