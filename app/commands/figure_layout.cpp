// pushbench figure layout: Fig. 10, the table with its starts and goal; with an obstacle sweep's
// results, the goals of its trials on the scene and what became of each.
#include <map>

#include "app/cli.h"
#include "app/commands/figure_parts.h"
#include "engine/experiment/results.h"
#include "engine/report/sweeps.h"
#include "engine/scene/assets.h"

namespace pushbench::app {

int run_layout(const FigureOptions& o) {
  const SceneDef scene = load_scene(resolve_asset(o.scene, "scenes"));
  const ObjectDef obj =
      load_object(resolve_asset(o.object.empty() ? "L-shape" : o.object, "objects"));
  const double aspect = scene.table_size.y / scene.table_size.x;
  const auto st = style_of(o, 6.0, std::max(1.0, 6.0 * aspect));
  // With an obstacle sweep's results, the goals of its trials on this scene and what became of
  // them: delivered, not, or refused by the one rule and why.
  std::vector<render::LayoutGoal> goals;
  if (!o.results.empty()) {
    using K = render::LayoutGoal::Kind;
    const std::map<std::string, K> refused = {{"off_table", K::kOffTable},
                                              {"no_room", K::kNoRoom},
                                              {"object_blocked", K::kObjectBlocked},
                                              {"no_way", K::kNoWay}};
    for (const TrialOutcome& t : load_results(o.results).trials) {
      if (t.spec.scene != o.scene && object_label(t.spec.scene) != scene.name) continue;
      const auto it = refused.find(t.result.refused);
      goals.push_back({t.spec.goal, t.spec.heading,
                       it != refused.end()  ? it->second
                       : t.result.success() ? K::kDelivered
                                            : K::kFailed});
    }
    if (goals.empty())
      throw InputError("--results: " + o.results + ": no trial on scene " + scene.name);
  }
  write_figure(render::figure_layout(scene, obj, st, goals), o, st);
  return kOk;
}

}  // namespace pushbench::app
