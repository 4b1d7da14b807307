// The sweeps' results as tables: Fig. 11 (the table), Fig. 9 (learning), the goal headings, the
// obstacle sweep, strategy transfer, the strategies a sweep used. Each report is its table data
// (`Table`), which `figure table` draws, and the Markdown the sweep writes beside its JSON.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/experiment/experiment.h"
#include "engine/report/table.h"

namespace pushbench {

/// How an object is named in a table: its file's stem when it was given as a path.
std::string object_label(const std::string& object);

/// Fig. 11 in the paper's layout: rows = starts, per object "dipole | ours" (success %), and
/// "ours, active" where the trials have the method "active"; methods absent are left out. One
/// table per three objects, as the paper prints them.
std::vector<Table> table_blocks(const std::vector<TrialOutcome>& trials);
std::string table_markdown(const std::vector<TrialOutcome>& trials);

/// The heading sweep: per start and object, success % position-only | with heading; then per
/// object the mean time of successes of each, their ratio, and the heading error.
std::string headings_markdown(const std::vector<TrialOutcome>& trials);

/// Fig. 9: rows = sample counts, columns = objects (x "random" | "active" where both
/// collections are in the trials), success %.
Table learning_table(const std::vector<TrialOutcome>& trials);
std::string learning_markdown(const std::vector<TrialOutcome>& trials);

/// The obstacle sweep: per scene, rows = starts, per object one column per method (success %);
/// then per scene and method the outcomes, touching, time, pushes and re-plans.
/// With several scenes, the same per family of generated layouts and for all of them.
std::string obstacles_markdown(const std::vector<TrialOutcome>& trials);
/// The family of a generated layout's name ("snake2-07": "snake"; "gen2-07": "mixed"), or "".
std::string layout_family(const std::string& scene);

/// The placement sweep (success at `coverage`): per object the trials, the share placed, the
/// share within the paper's rule, the mean best coverage, the median time and pushes of the
/// placed, and the median position and heading errors at their end; then all objects.
Table placement_table(const std::vector<TrialOutcome>& trials, double coverage);
std::string placement_markdown(const std::vector<TrialOutcome>& trials, double coverage);

/// Strategy transfer: per pair, frozen success, adapting success in blocks of 20, deliveries to
/// 95 %.
std::string transfer_markdown(const std::vector<TransferOutcome>& results);

/// The strategies a sweep used, in the objects' order (random before active): samples, and how
/// much of the stance x direction and motion bins they cover.
std::string strategies_markdown(const std::map<std::string, std::vector<PushSample>>& strategies,
                                const std::vector<std::string>& objects);

/// How the heading error falls over the deliveries to a goal with a heading, per object: at each
/// simulated second, the median of |heading error| over its trials, a trial that has ended held
/// at its last value (the object rests there). Up to the 90th percentile of the trials' lengths.
struct HeadingCurve {
  std::string object;
  std::vector<double> median;  // rad, one per simulated second from 0
};
std::vector<HeadingCurve> heading_curves(const std::vector<TrialOutcome>& trials);

/// The mean coverage of each object's trials, per simulated second from 0 to the longest trial;
/// a trial that has ended counts with its last coverage.
struct CoverageCurve {
  std::string object;
  std::vector<double> mean;  // in [0, 1], one per simulated second
};
std::vector<CoverageCurve> coverage_curves(const std::vector<TrialOutcome>& trials);

/// Each object's trial with the least final coverage (the first of equals), in the objects'
/// order: the worst placements.
std::vector<TrialOutcome> worst_placements(const std::vector<TrialOutcome>& trials);

}  // namespace pushbench
