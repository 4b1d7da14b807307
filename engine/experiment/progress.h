// How far a sweep has gone, from its files alone: the journals of its running parts and the
// results of its finished ones. A sweep in one process and one divided into shards (on one
// machine or as a Slurm job array) are read the same way.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace pushbench {

/// Where shard i of n of the sweep at `prefix` keeps its files: PREFIX.shard-I-of-N(.json,
/// .partial.jsonl).
std::string shard_prefix(const std::string& prefix, int index, int count);

/// One part of a sweep: the whole of it, or one shard.
struct ShardProgress {
  enum class State { kWaiting, kRunning, kDone };
  std::string shard;  // "i/n"
  std::string file;   // the journal or results file read ("" when there is none yet)
  State state = State::kWaiting;
  int done = 0;      // trials finished
  int total = -1;    // trials it has; -1: not known yet (no journal, no results)
  int failures = 0;  // finished trials that did not succeed
};

/// The trials finished within this last stretch of wall time make the rate (s).
inline constexpr double kRateWindow = 600.0;

struct SweepProgress {
  std::vector<ShardProgress> shards;  // in shard order; one part "0/1" for an undivided sweep
  bool merged = false;                // PREFIX.json holds the whole sweep and nothing runs
  int done = 0;
  int total = -1;  // -1 while a shard's count is not known
  int failures = 0;
  std::optional<double> rate;  // trials per second over the last kRateWindow, all parts together
  std::optional<double> left;  // s to go at that rate, when the total is known
};

/// Reads the sweep at `prefix` as it is at wall time `now` (s since the epoch, the clock the
/// journals stamp their trials with). Throws InputError when there is no sweep there, when a
/// file is unreadable (naming it and the line), or when shards of two divisions are there.
SweepProgress read_progress(const std::string& prefix, double now);

}  // namespace pushbench
