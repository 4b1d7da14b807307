#include "engine/experiment/progress.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "engine/core/error.h"
#include "engine/experiment/journal.h"
#include "engine/experiment/results.h"

namespace fs = std::filesystem;

namespace pushbench {

std::string shard_prefix(const std::string& prefix, int index, int count) {
  return prefix + ".shard-" + std::to_string(index) + "-of-" + std::to_string(count);
}

namespace {

/// A part's journal: its count from the first line, its trials (with their stamps) after it.
/// `stamps` gathers the "at" of every trial that has one.
ShardProgress read_journal(const std::string& path, nlohmann::json& identity,
                           std::vector<double>& stamps) {
  ShardProgress p;
  p.file = path;
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1) {
      const nlohmann::json head = journal_head(line, path);
      identity = head["sweep"];
      if (head.contains("trials") && head["trials"].is_number_unsigned())
        p.total = head["trials"].get<int>();
      continue;
    }
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;  // a line being written, or half-written by a crash
    const TrialOutcome t = trial_from_json(j, path + ":" + std::to_string(n), 0);
    ++p.done;
    p.failures += !t.result.success();
    if (j.contains("at") && j["at"].is_number()) stamps.push_back(j["at"].get<double>());
  }
  if (n == 0) throw InputError(path + ": empty, not a sweep journal");
  p.state = p.done > 0 ? ShardProgress::State::kRunning : ShardProgress::State::kWaiting;
  return p;
}

/// A finished part's results file.
ShardProgress read_results(const std::string& path, nlohmann::json& identity) {
  const ResultsFile r = load_results(path);
  ShardProgress p;
  p.file = path;
  p.state = ShardProgress::State::kDone;
  p.done = p.total = static_cast<int>(r.trials.size());
  for (const TrialOutcome& t : r.trials) p.failures += !t.result.success();
  identity = r.meta.value("sweep", nlohmann::json::object()).value("identity", nlohmann::json());
  return p;
}

/// A part from whichever of its files is there: the journal while it runs (also over results
/// of an earlier run), else the results. False when neither is.
bool read_part(const std::string& part, ShardProgress& p, nlohmann::json& identity,
               std::vector<double>& stamps) {
  if (fs::exists(part + ".partial.jsonl")) {
    p = read_journal(part + ".partial.jsonl", identity, stamps);
    identity.erase("shard");
    return true;
  }
  if (fs::exists(part + ".json")) {
    p = read_results(part + ".json", identity);
    return true;
  }
  return false;
}

/// The shard count of the shards beside `prefix` (0: none); throws InputError when files of
/// two divisions are there.
int shard_division(const std::string& prefix) {
  const fs::path dir =
      fs::path(prefix).parent_path().empty() ? fs::path(".") : fs::path(prefix).parent_path();
  const std::string base = fs::path(prefix).filename().string();
  std::map<int, bool> divisions;  // shard counts seen
  std::error_code ec;
  if (fs::is_directory(dir, ec)) {
    const std::regex name(R"(\.shard-(\d+)-of-(\d+)\.(json|partial\.jsonl))");
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string f = e.path().filename().string();
      std::smatch m;
      if (f.size() > base.size() && f.compare(0, base.size(), base) == 0) {
        const std::string rest = f.substr(base.size());
        if (std::regex_match(rest, m, name) && m[2].length() < 7) divisions[std::stoi(m[2])] = true;
      }
    }
  }
  if (divisions.size() > 1) {
    std::string counts;
    for (const auto& [n, seen] : divisions)
      counts += (counts.empty() ? "" : " and ") + std::to_string(n);
    throw InputError(prefix + ": shards of " + counts +
                     " are both there (PREFIX.shard-I-of-N); keep one division's files");
  }
  return divisions.empty() ? 0 : divisions.begin()->first;
}

/// The sweep's totals over its shards, and its rate from the trials' `stamps` (s) within
/// kRateWindow of `now` (s).
void add_totals(SweepProgress& s, const std::vector<double>& stamps, double now) {
  s.total = 0;
  for (const ShardProgress& p : s.shards) {
    s.done += p.done;
    s.failures += p.failures;
    if (p.total < 0 || s.total < 0)
      s.total = -1;
    else
      s.total += p.total;
  }
  // The rate: the trials stamped within the window, counted from the first of them to now (a
  // stall slows it; hours-old stamps of a resumed run do not).
  std::vector<double> recent;
  for (double t : stamps)
    if (t >= now - kRateWindow && t <= now) recent.push_back(t);
  if (recent.size() >= 2 && !s.merged) {
    const double span = now - *std::min_element(recent.begin(), recent.end());
    if (span > 0.0) {
      s.rate = (recent.size() - 1) / span;
      if (s.total >= 0) s.left = (s.total - s.done) / *s.rate;
    }
  }
}

}  // namespace

SweepProgress read_progress(const std::string& prefix, double now) {
  SweepProgress s;
  std::vector<double> stamps;
  std::vector<nlohmann::json> identities;
  if (const int n = shard_division(prefix); n > 0) {
    for (int i = 0; i < n; ++i) {
      ShardProgress p;
      nlohmann::json id;
      if (!read_part(shard_prefix(prefix, i, n), p, id, stamps))
        p = ShardProgress{};
      else
        identities.push_back(id);
      p.shard = std::to_string(i) + "/" + std::to_string(n);
      s.shards.push_back(p);
    }
  }
  // The whole sweep: a process running all of it, or the merge of the shards.
  ShardProgress whole;
  nlohmann::json whole_id;
  const bool has_whole = read_part(prefix, whole, whole_id, stamps);
  if (s.shards.empty()) {
    if (!has_whole) {
      const bool suffixed = prefix.size() > 5 && prefix.compare(prefix.size() - 5, 5, ".json") == 0;
      throw InputError(prefix + ": no sweep there (no " + prefix + ".json, " + prefix +
                       ".partial.jsonl or " + prefix + ".shard-I-of-N files)" +
                       (suffixed ? "; give the sweep's PREFIX, without .json" : ""));
    }
    whole.shard = "0/1";
    s.shards.push_back(whole);
    s.merged = whole.state == ShardProgress::State::kDone;
  } else {
    // Merged: the results of the whole sweep the shards are of, and no shard still running.
    s.merged = has_whole && whole.state == ShardProgress::State::kDone &&
               std::all_of(identities.begin(), identities.end(),
                           [&](const nlohmann::json& id) { return id == whole_id; }) &&
               std::all_of(s.shards.begin(), s.shards.end(), [](const ShardProgress& p) {
                 return p.state == ShardProgress::State::kDone;
               });
  }
  add_totals(s, stamps, now);
  return s;
}

}  // namespace pushbench
