// The journal of a running sweep (PREFIX.partial.jsonl): a first line with the sweep's options
// and its number of trials, then each trial as it finishes (with the wall time it finished at,
// for the progress view), synced to disk. An interrupted sweep loses at most the trials in
// flight, and `--resume` runs only the ones it lacks.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/experiment/experiment.h"

namespace pushbench {

/// The keys of `a` whose values `b` lacks or holds otherwise, comma-separated ("" when none);
/// "input_files" is said as what it means (the scene or object files were edited).
std::string differing_keys(const nlohmann::json& a, const nlohmann::json& b);

/// A journal's first line, `line` of the file at `path`, as JSON: {"sweep": the options it was
/// started with, "trials": how many it has (journals from before it was kept lack it)}.
/// Throws InputError naming the file's first line when it is not a sweep journal's.
nlohmann::json journal_head(const std::string& line, const std::string& path);
/// The first line of the journal at `path`, as journal_head() reads it.
nlohmann::json read_journal_head(const std::string& path);

/// Seconds since the epoch (wall time), as a journal stamps its trials.
using WallClock = std::function<double()>;

class SweepJournal {
 public:
  /// Starts the journal at `path` for `specs`, or with `resume` takes the trials an earlier run
  /// of the same sweep (same `options`) left there. Throws InputError when a journal is there
  /// and `resume` is not given, when its options differ (naming them), or when a line (other
  /// than a last, half-written one) is malformed or foreign to the sweep. With `clock`, each
  /// trial's line says when it finished ("at", s since the epoch); the lines taken up keep
  /// theirs.
  SweepJournal(std::string path, const nlohmann::json& options, const std::vector<TrialSpec>& specs,
               bool resume, WallClock clock = nullptr);
  /// The specs no earlier run finished, in order.
  std::vector<TrialSpec> remaining() const;
  int resumed() const { return static_cast<int>(done_.size()); }
  /// Appends a finished trial (synced).
  void record(const TrialOutcome& t);
  /// The earlier trials and `fresh` together, in the order of the specs.
  std::vector<TrialOutcome> all(const std::vector<TrialOutcome>& fresh) const;
  /// Deletes the journal, once the results are safely written.
  void remove();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<TrialSpec> specs_;
  std::vector<TrialOutcome> done_;
  WallClock clock_;
  std::unique_ptr<SyncedAppender> out_;
};

}  // namespace pushbench
