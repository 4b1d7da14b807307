// pushbench experiment status: how far a sweep has gone, from its journals and results: per
// shard and in all, its failures, the time left; with --watch a bar until the results are
// written. A sweep in one process, shards run by hand and a Slurm job array read alike.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "app/commands/experiment/common.h"
#include "engine/experiment/progress.h"

namespace fs = std::filesystem;

namespace pushbench::app {

namespace {

std::string duration_text(double s) {
  char b[32];
  if (s < 90)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(b, sizeof b, "%.0f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

const char* state_name(const ShardProgress& p) {
  switch (p.state) {
    case ShardProgress::State::kDone:
      return "done";
    case ShardProgress::State::kRunning:
      return "running";
    default:
      return p.total < 0 ? "not started" : "waiting";
  }
}

std::string count_text(int done, int total) {
  return std::to_string(done) + "/" + (total < 0 ? std::string("?") : std::to_string(total));
}

/// "37 %, about 4 min left (9.2 trials/min)", as far as it is known.
std::string pace_text(const SweepProgress& s) {
  std::string t;
  if (s.total > 0) t = std::to_string(static_cast<int>(100.0 * s.done / s.total)) + " %";
  if (s.merged) return t;
  if (s.left) {
    char b[64];
    std::snprintf(b, sizeof b, "about %s left (%.1f trials/min)", duration_text(*s.left).c_str(),
                  *s.rate * 60.0);
    t += (t.empty() ? "" : ", ") + std::string(b);
  } else if (s.done < (s.total < 0 ? s.done + 1 : s.total)) {
    t += (t.empty() ? "" : ", ") + std::string("time left not known yet");
  }
  return t;
}

/// The job ids of a sweep submitted with --slurm, as "collection 12, array 13, merge 14".
std::string slurm_jobs(const std::string& prefix, nlohmann::json* jobs) {
  std::ifstream in(prefix + ".slurm/jobs.json");
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  // Not the file --slurm writes (its ids are strings of digits): no Slurm view.
  if (!j.is_object()) return "";
  for (const char* k : {"collect", "array", "merge"})
    if (j.contains(k) && (!j[k].is_string() || j[k].get<std::string>().find_first_not_of(
                                                   "0123456789") != std::string::npos))
      return "";
  if (jobs) *jobs = j;
  std::string t = "Slurm jobs: collection " + j.value("collect", std::string("?"));
  if (!j.value("array", std::string()).empty()) t += ", array " + j.value("array", std::string());
  return t + ", merge " + j.value("merge", std::string("?"));
}

void print_view(const std::string& prefix, const SweepProgress& s) {
  const std::string jobs = slurm_jobs(prefix, nullptr);
  std::printf("%s: %zu %s%s\n", prefix.c_str(), s.shards.size(),
              s.shards.size() == 1 ? "part" : "shards",
              jobs.empty() ? "" : (" (" + jobs + ")").c_str());
  std::printf("  %-7s %11s %9s  %s\n", "shard", "trials", "failures", "state");
  for (const ShardProgress& p : s.shards)
    std::printf("  %-7s %11s %9d  %s\n", p.shard.c_str(), count_text(p.done, p.total).c_str(),
                p.failures, state_name(p));
  std::printf("  %-7s %11s %9d  %s\n", "all", count_text(s.done, s.total).c_str(), s.failures,
              pace_text(s).c_str());
  if (s.merged)
    std::printf("written: %s.json and %s.md (%d trials, %d failures)\n", prefix.c_str(),
                prefix.c_str(), s.done, s.failures);
}

/// One line: a bar, the count, the failures and the time left.
std::string bar_line(const SweepProgress& s) {
  constexpr int kWidth = 30;
  const int filled = s.total > 0 ? static_cast<int>(std::floor(kWidth * s.done / s.total)) : 0;
  std::string bar = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] ";
  bar += count_text(s.done, s.total) + " trials, " + std::to_string(s.failures) + " failures";
  const std::string pace = pace_text(s);
  if (!pace.empty()) bar += ", " + pace;
  return bar;
}

/// Whether any of the sweep's Slurm jobs (as slurm_jobs() checked them) is still queued or
/// running; true where that cannot be told (no squeue), so that the watch goes on.
bool jobs_queued(const nlohmann::json& jobs) {
  std::string ids;
  for (const char* k : {"collect", "array", "merge"})
    if (!jobs.value(k, std::string()).empty())
      ids += (ids.empty() ? "" : ",") + jobs.value(k, std::string());
  if (ids.empty()) return true;
  const ProgramOutput r = run_program({"squeue", "-h", "-o", "%i", "-j", ids});
  if (r.status == 0) return !r.out.empty();
  // Not started: no squeue here; otherwise squeue no longer knows the ids (long gone).
  return r.status < 0;
}

int run_status(const ExperimentOptions& o) {
  if (o.inputs.size() != 1) throw InputError("status: give one sweep's PREFIX");
  const std::string& prefix = o.inputs[0];
  if (!(o.watch_interval > 0.0 && o.watch_interval <= 3600.0))
    throw InputError("--interval: must be in (0, 3600] s");
  SweepProgress s = read_progress(prefix, wall_seconds());
  if (!o.watch) {
    print_view(prefix, s);
    return kOk;
  }
  nlohmann::json jobs;
  const bool slurm = !slurm_jobs(prefix, &jobs).empty();
  const bool tty = isatty(fileno(stdout));
  std::string last;
  for (;;) {
    const std::string line = bar_line(s);
    if (tty) {
      std::printf("\r%s\033[K", line.c_str());
    } else if (line != last) {
      std::printf("%s\n", line.c_str());
    }
    std::fflush(stdout);
    last = line;
    if (s.merged) break;
    // The jobs gone without the results written: a task or the merge failed.
    if (slurm && !jobs_queued(jobs)) {
      s = read_progress(prefix, wall_seconds());
      if (s.merged) continue;
      if (tty) std::printf("\n");
      std::fprintf(stderr,
                   "pushbench: error: %s: the Slurm jobs have left the queue and the results "
                   "are not written; see %s.slurm/*.log, then submit it again with --resume\n",
                   prefix.c_str(), prefix.c_str());
      print_view(prefix, s);
      return kJobFailed;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(o.watch_interval));
    s = read_progress(prefix, wall_seconds());
  }
  if (tty) std::printf("\n");
  print_view(prefix, s);
  return kOk;
}

}  // namespace

void register_status(CLI::App* e, const SharedOptions& o, Action& action) {
  CLI::App* st = e->add_subcommand(
      "status",
      "How far a sweep has gone: trials done of all per shard and in all, failures so far and "
      "the time left, from PREFIX.partial.jsonl, PREFIX.json and PREFIX.shard-I-of-N.* (a sweep "
      "in one process, shards, or a --slurm job array).");
  st->add_option("prefix", o->inputs, "The sweep's --out PREFIX")->required()->expected(1);
  st->add_flag("--watch", o->watch,
               "Show a progress bar that updates until the results are written (exit 1 when "
               "the sweep's Slurm jobs end without them)");
  st->add_option("--interval", o->watch_interval, "--watch: seconds between reads")
      ->capture_default_str();
  st->callback([o, &action] { action = [o] { return run_status(*o); }; });
}

}  // namespace pushbench::app
