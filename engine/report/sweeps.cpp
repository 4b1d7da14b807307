#include "engine/report/sweeps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "engine/core/stats.h"
#include "engine/report/sweep_parts.h"
#include "engine/strategy/coverage.h"

namespace pushbench {

std::string object_label(const std::string& object) {
  if (object.find('/') == std::string::npos && !object.ends_with(".json")) return object;
  std::string stem = object.substr(object.find_last_of('/') + 1);
  if (stem.ends_with(".json")) stem.resize(stem.size() - 5);
  return stem;
}

using namespace report_detail;

namespace {
bool any_trial(const TrialSpec&) { return true; }

}  // namespace

std::vector<Table> table_blocks(const std::vector<TrialOutcome>& trials) {
  std::vector<Method> methods;
  for (const Method& m :
       std::vector<Method>{{"dipole", "dipole"}, {"learned", "ours"}, {"active", "ours, active"}})
    if (std::any_of(trials.begin(), trials.end(),
                    [&](const TrialOutcome& t) { return t.spec.method == m.name; }))
      methods.push_back(m);
  return per_start(trials, methods, "Initial position", any_trial);
}

std::string table_markdown(const std::vector<TrialOutcome>& trials) {
  return markdown_blocks(table_blocks(trials));
}

std::string headings_markdown(const std::vector<TrialOutcome>& trials) {
  const auto objects = ordered(trials, &TrialSpec::object);
  const auto starts = sorted_starts(trials);
  std::string md = markdown_blocks(per_start(
      trials, {{"learned", "position"}, {"pose", "with heading"}}, "Initial position", any_trial));
  md +=
      "| object | position % | with heading % | worst cell with heading % | mean time position (s) "
      "| mean time with heading (s) | ratio | heading error at success, mean / max (deg) | "
      "turning pushes per success |\n|---|---|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const auto& o : objects) {
    const auto [okp, np] =
        count(trials, [&](const TrialSpec& x) { return x.object == o && x.method == "learned"; });
    const auto [okh, nh] =
        count(trials, [&](const TrialSpec& x) { return x.object == o && x.method == "pose"; });
    double worst = 100.0;
    for (const auto& s : starts) {
      const auto [ok, n] = count(trials, [&](const TrialSpec& x) {
        return x.object == o && x.start == s && x.method == "pose";
      });
      if (n > 0) worst = std::min(worst, 100.0 * ok / n);
    }
    double tp = 0, th = 0, emean = 0, emax = 0, turns = 0;
    for (const auto& t : trials) {
      if (t.spec.object != o || !t.result.success()) continue;
      if (t.spec.method == "learned") tp += t.result.time;
      if (t.spec.method != "pose") continue;
      th += t.result.time;
      const double e = std::abs(t.result.final_heading_error) * 180.0 / kPi;
      emean += e;
      emax = std::max(emax, e);
      turns += t.result.turns;
    }
    tp /= std::max(1, okp);
    th /= std::max(1, okh);
    std::snprintf(
        buf, sizeof buf, "| %s | %s | %s | %.0f | %.1f | %.1f | %.2f | %.1f / %.1f | %.1f |\n",
        object_label(o).c_str(), percent(okp, np).c_str(), percent(okh, nh).c_str(), worst, tp, th,
        tp > 0 ? th / tp : 0.0, emean / std::max(1, okh), emax, turns / std::max(1, okh));
    md += buf;
  }
  return md;
}

Table placement_table(const std::vector<TrialOutcome>& trials, double coverage) {
  Table t;
  char c[32];
  std::snprintf(c, sizeof c, "%g", coverage);
  t.header = {"object",
              "trials",
              std::string("coverage >= ") + c + " %",
              "paper's rule %",
              "mean best coverage",
              "median time placed (s)",
              "median pushes placed",
              "median error placed (mm)",
              "median heading error placed (deg)"};
  auto row = [&](const std::string& label, auto match) {
    int n = 0, placed = 0, paper = 0;
    double best = 0.0;
    std::vector<double> times, pushes, errors, headings;
    for (const auto& x : trials) {
      if (!match(x.spec)) continue;
      ++n;
      best += std::max(0.0, x.result.best_coverage);
      if (x.result.time_to_paper >= 0.0) ++paper;
      if (!x.result.success()) continue;
      ++placed;
      times.push_back(x.result.time);
      pushes.push_back(x.result.pushes);
      errors.push_back(x.result.final_error * 1000.0);
      headings.push_back(std::abs(x.result.final_heading_error) * 180.0 / kPi);
    }
    auto median = [](const std::vector<double>& v, int digits) {
      return v.empty() ? std::string("-") : fixed(quantile(v, 0.5), digits);
    };
    t.rows.push_back({label, std::to_string(n), percent(placed, n), percent(paper, n),
                      n ? fixed(best / n, 3) : "-", median(times, 0), median(pushes, 0),
                      median(errors, 1), median(headings, 2)});
  };
  for (const auto& o : ordered(trials, &TrialSpec::object))
    row(object_label(o), [&](const TrialSpec& s) { return s.object == o; });
  row("all", [](const TrialSpec&) { return true; });
  return t;
}

std::string placement_markdown(const std::vector<TrialOutcome>& trials, double coverage) {
  return markdown(placement_table(trials, coverage));
}

Table learning_table(const std::vector<TrialOutcome>& trials) {
  const auto objects = ordered(trials, &TrialSpec::object);
  std::set<int> counts;
  for (const auto& t : trials) counts.insert(t.spec.samples);
  // One column per object, or per object and collection when both are there.
  const auto methods = ordered(trials, &TrialSpec::method);
  const bool both = methods.size() > 1;
  Table t;
  t.header.push_back("samples");
  for (const auto& o : objects)
    for (const auto& m : methods)
      t.header.push_back(object_label(o) + (both ? (m == "active" ? " active" : " random") : ""));
  for (int c : counts) {
    std::vector<std::string> row{std::to_string(c)};
    for (const auto& o : objects)
      for (const auto& m : methods) {
        const auto [ok, n] = count(trials, [&](const TrialSpec& x) {
          return x.object == o && x.samples == c && x.method == m;
        });
        row.push_back(percent(ok, n));
      }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string learning_markdown(const std::vector<TrialOutcome>& trials) {
  return markdown(learning_table(trials));
}

std::string transfer_markdown(const std::vector<TransferOutcome>& results) {
  size_t n = 0;
  for (const auto& r : results) n = std::max(n, r.adapting.size());
  Table t;
  t.header = {"object", "strategy of", "frozen %", "adapting %"};
  for (size_t b = 0; b < n; b += 20)
    t.header.push_back(std::to_string(b + 1) + "-" + std::to_string(std::min(n, b + 20)));
  t.header.push_back("deliveries to 95 %");
  t.header.push_back("samples before / after");
  auto ok = [](const std::vector<TrialOutcome>& v, size_t from, size_t to) {
    int k = 0;
    for (size_t i = from; i < to && i < v.size(); ++i) k += v[i].result.success();
    return k;
  };
  for (const auto& r : results) {
    std::string source = object_label(r.source);  // a strategy key: "NAME@active" if active
    if (source.ends_with("@active")) source = source.substr(0, source.size() - 7) + " (active)";
    std::vector<std::string> row{
        object_label(r.target), source,
        percent(ok(r.frozen, 0, r.frozen.size()), static_cast<int>(r.frozen.size())),
        percent(ok(r.adapting, 0, r.adapting.size()), static_cast<int>(r.adapting.size()))};
    for (size_t b = 0; b < n; b += 20) {
      const size_t e = std::min(r.adapting.size(), b + 20);
      row.push_back(b < e ? percent(ok(r.adapting, b, e), static_cast<int>(e - b)) : "-");
    }
    row.push_back(r.to_95 > 0 ? std::to_string(r.to_95)
                              : "not within " + std::to_string(r.adapting.size()));
    row.push_back(std::to_string(r.samples_before) + " / " + std::to_string(r.samples_after));
    t.rows.push_back(std::move(row));
  }
  return markdown(t);
}

std::string strategies_markdown(const std::map<std::string, std::vector<PushSample>>& strategies,
                                const std::vector<std::string>& objects) {
  Table t;
  t.header = {"strategy",
              "collection",
              "samples (supplemental)",
              "stance x direction bins filled",
              "samples per bin",
              "object motion directions"};
  char b[256];
  for (const auto& n : objects)
    for (const std::string& key : {strategy_key(n, "learned"), strategy_key(n, "active")}) {
      const auto it = strategies.find(key);
      if (it == strategies.end()) continue;
      const auto& samples = it->second;
      const Coverage c = coverage_of(samples);
      int supplemental = 0;
      for (const auto& smp : samples) supplemental += smp.source == SampleSource::kSupplemental;
      const bool active = key.ends_with("@active");
      std::snprintf(b, sizeof b, "%zu (%d)", samples.size(), supplemental);
      std::vector<std::string> row{active ? key.substr(0, key.size() - 7) : key,
                                   active ? "active" : "random", b};
      std::snprintf(b, sizeof b, "%.0f %%", 100.0 * c.control_filled());
      row.push_back(b);
      std::snprintf(b, sizeof b, "%d-%d", c.control_min(), c.control_max());
      row.push_back(b);
      std::snprintf(b, sizeof b, "%.0f %%", 100.0 * c.motion_filled());
      row.push_back(b);
      t.rows.push_back(std::move(row));
    }
  return markdown(t);
}

std::vector<HeadingCurve> heading_curves(const std::vector<TrialOutcome>& trials) {
  std::vector<HeadingCurve> out;
  for (const auto& o : ordered(trials, &TrialSpec::object)) {
    std::vector<const std::vector<double>*> runs;
    for (const auto& t : trials)
      if (t.spec.object == o && !t.result.heading_errors.empty())
        runs.push_back(&t.result.heading_errors);
    if (runs.empty()) continue;
    std::vector<size_t> lengths;
    for (const auto* r : runs) lengths.push_back(r->size());
    std::sort(lengths.begin(), lengths.end());
    const size_t end = lengths[std::min(lengths.size() - 1, lengths.size() * 9 / 10)];
    HeadingCurve c{o, {}};
    std::vector<double> at(runs.size());
    for (size_t s = 0; s < end; ++s) {
      for (size_t i = 0; i < runs.size(); ++i)
        at[i] = std::abs((*runs[i])[std::min(s, runs[i]->size() - 1)]);
      // The lower median of an even count: a value some trial had, not a mean of two.
      std::nth_element(at.begin(), at.begin() + (at.size() - 1) / 2, at.end());
      c.median.push_back(at[(at.size() - 1) / 2]);
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<CoverageCurve> coverage_curves(const std::vector<TrialOutcome>& trials) {
  std::vector<CoverageCurve> out;
  for (const auto& o : ordered(trials, &TrialSpec::object)) {
    std::vector<const std::vector<double>*> runs;
    size_t end = 0;
    for (const auto& t : trials)
      if (t.spec.object == o && !t.result.coverages.empty()) {
        runs.push_back(&t.result.coverages);
        end = std::max(end, t.result.coverages.size());
      }
    if (runs.empty()) continue;
    CoverageCurve c{o, {}};
    for (size_t s = 0; s < end; ++s) {
      double sum = 0.0;
      for (const auto* r : runs) sum += (*r)[std::min(s, r->size() - 1)];
      c.mean.push_back(sum / static_cast<double>(runs.size()));
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<TrialOutcome> worst_placements(const std::vector<TrialOutcome>& trials) {
  std::vector<TrialOutcome> out;
  for (const auto& o : ordered(trials, &TrialSpec::object)) {
    const TrialOutcome* worst = nullptr;
    for (const auto& t : trials)
      if (t.spec.object == o && t.result.coverage >= 0.0 &&
          (!worst || t.result.coverage < worst->result.coverage))
        worst = &t;
    if (worst) out.push_back(*worst);
  }
  return out;
}

}  // namespace pushbench
