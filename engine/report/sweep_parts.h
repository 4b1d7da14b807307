// Inside the report module: the pieces the sweeps' tables are made of (sweeps.cpp,
// obstacle_report.cpp).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "engine/experiment/experiment.h"
#include "engine/report/sweeps.h"
#include "engine/report/table.h"

namespace pushbench::report_detail {

/// The values of `field` in the order the trials first give them.
inline std::vector<std::string> ordered(const std::vector<TrialOutcome>& trials,
                                        std::string TrialSpec::*field) {
  std::vector<std::string> out;
  for (const auto& t : trials)
    if (std::find(out.begin(), out.end(), t.spec.*field) == out.end()) out.push_back(t.spec.*field);
  return out;
}

inline std::vector<std::string> sorted_starts(const std::vector<TrialOutcome>& trials) {
  auto starts = ordered(trials, &TrialSpec::start);
  std::sort(starts.begin(), starts.end());
  return starts;
}

/// Successes and trials of those that `match`.
template <class Match>
std::pair<int, int> count(const std::vector<TrialOutcome>& trials, Match match) {
  int ok = 0, n = 0;
  for (const auto& t : trials)
    if (match(t.spec)) {
      ++n;
      ok += t.result.success();
    }
  return {ok, n};
}

struct Method {
  std::string name;   // the trials' method
  std::string title;  // its column's title
};

/// Rows = starts, columns = objects x `methods`, three objects to a table; each cell the
/// success % of the trials that `in` keeps with that object, start and method.
template <class In>
std::vector<Table> per_start(const std::vector<TrialOutcome>& trials,
                             const std::vector<Method>& methods, const std::string& first, In in) {
  const auto objects = ordered(trials, &TrialSpec::object);
  const auto starts = sorted_starts(trials);
  std::vector<Table> blocks;
  for (size_t b = 0; b < objects.size(); b += 3) {
    const size_t e = std::min(objects.size(), b + 3);
    Table t;
    t.header.push_back(first);
    for (size_t i = b; i < e; ++i)
      for (const auto& m : methods) t.header.push_back(object_label(objects[i]) + " " + m.title);
    for (const auto& s : starts) {
      std::vector<std::string> row{s};
      for (size_t i = b; i < e; ++i)
        for (const auto& m : methods) {
          const auto [ok, n] = count(trials, [&](const TrialSpec& x) {
            return in(x) && x.object == objects[i] && x.start == s && x.method == m.name;
          });
          row.push_back(percent(ok, n));
        }
      t.rows.push_back(std::move(row));
    }
    blocks.push_back(std::move(t));
  }
  return blocks;
}

/// Each table as Markdown, a blank line after each.
inline std::string markdown_blocks(const std::vector<Table>& blocks) {
  std::string md;
  for (const Table& t : blocks) md += markdown(t) + "\n";
  return md;
}

}  // namespace pushbench::report_detail
