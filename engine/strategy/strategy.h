// A pushing strategy: the samples of one object plus metadata, and its CSV file format
// (docs/DESIGN.md section 7): append-only writes flushed to disk per sample, atomic whole-file
// saves, a loader that names the line and column of any bad row and loads nothing partial.
#pragma once

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/strategy/sample.h"

namespace pushbench {

struct PushStrategy {
  std::map<std::string, std::string>
      meta;  // object, robot_radius, seed, created, collection_time...
  std::vector<PushSample> samples;
  /// Samples of the random initial collection (the rest are supplemental).
  int initial_count() const {
    int n = 0;
    for (const auto& s : samples) n += s.source == SampleSource::kInitial;
    return n;
  }
};

/// Loads a strategy; throws InputError "FILE:LINE:COLUMN: reason" for the first bad row.
/// A last row cut mid-write (no final newline) by a crash is dropped, and noted in `warning`.
PushStrategy load_strategy(const std::string& path, std::string* warning = nullptr);
/// The same from text; `path` names it in messages (an upload: "PUT /api/strategy").
PushStrategy parse_strategy(const std::string& text, const std::string& path,
                            std::string* warning = nullptr);
/// Writes the whole file atomically: temp file in the same directory, fsync, rename.
/// Throws InputError when the directory is not writable.
void save_strategy(const PushStrategy& strategy, const std::string& path);

/// How a strategy was collected, from its metadata: "random" (the paper's; also every strategy
/// written before the field existed) or "active" (collect --active).
std::string collection_of(const std::map<std::string, std::string>& meta);
/// The CSV text of a strategy (what save_strategy writes).
std::string format_strategy(const PushStrategy& strategy);
/// One data row, without the newline; round-trips doubles exactly.
std::string format_sample(const PushSample& s);

/// Append-only writer for long collections: the header and metadata at open, then one row per
/// sample, each flushed and synced to disk, so that a crash loses at most the sample in flight.
class StrategyWriter {
 public:
  /// Creates (truncates) `path` and writes the header. Throws InputError when it cannot.
  StrategyWriter(const std::string& path, const std::map<std::string, std::string>& meta,
                 bool sync = true);
  /// Appends rows to an existing, complete strategy file (one save_strategy wrote).
  static std::unique_ptr<StrategyWriter> append_to(const std::string& path, bool sync = true);
  ~StrategyWriter();
  StrategyWriter(const StrategyWriter&) = delete;
  StrategyWriter& operator=(const StrategyWriter&) = delete;
  void append(const PushSample& s);
  const std::string& path() const { return out_.path(); }

 private:
  StrategyWriter(const std::string& path, bool sync, int /*append*/) : out_(path, false, sync) {}
  SyncedAppender out_;
};

}  // namespace pushbench
