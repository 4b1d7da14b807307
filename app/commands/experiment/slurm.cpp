// A sweep spread over a Slurm cluster: a job that collects its strategies once, a job array
// whose task i runs shard i/N of the same command (--resume, so that a requeued or resubmitted
// task goes on from its journal), and a merge that depends on the array. pushbench writes the
// scripts and calls sbatch; Slurm schedules.
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "app/commands/experiment/common.h"
#include "engine/core/atomic_file.h"
#include "engine/experiment/journal.h"
#include "engine/experiment/progress.h"
#include "engine/experiment/results.h"

extern char** environ;

namespace fs = std::filesystem;

namespace pushbench::app {

namespace {

/// `text` split into words as a shell would (spaces; '...' and "..." quoting; backslash).
std::vector<std::string> shell_words(const std::string& text, const std::string& flag) {
  std::vector<std::string> words;
  std::string w;
  bool in_word = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(w), w.clear(), in_word = false;
    } else if (c == '\'' || c == '"') {
      const size_t end = text.find(c, i + 1);
      if (end == std::string::npos)
        throw InputError(flag + ": unterminated " + std::string(1, c) + " in '" + text + "'");
      w += text.substr(i + 1, end - i - 1);
      in_word = true;
      i = end;
    } else if (c == '\\' && i + 1 < text.size()) {
      w += text[++i];
      in_word = true;
    } else {
      w += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(w);
  return words;
}

/// --slurm-args as sbatch's flags: every word an option or the value right after one; none of
/// the flags pushbench sets itself.
std::vector<std::string> sbatch_flags(const std::string& text) {
  const std::vector<std::string> words = shell_words(text, "--slurm-args");
  static const std::set<std::string> ours = {
      "-a",       "--array", "-d",      "--dependency", "--wrap",     "--parsable", "-o",
      "--output", "-D",      "--chdir", "-J",           "--job-name", "--requeue",  "--no-requeue"};
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w.empty() || w[0] != '-') {
      const bool value =
          i > 0 && words[i - 1][0] == '-' && words[i - 1].find('=') == std::string::npos;
      if (!value)
        throw InputError("--slurm-args: '" + w +
                         "' is not one of sbatch's flags (e.g. --partition=" + w + ")");
      continue;
    }
    const std::string name = w.substr(0, w.find('='));
    if (ours.count(name))
      throw InputError("--slurm-args: " + name +
                       " is set by pushbench for each job (its array, dependencies, output, "
                       "name and requeueing)");
  }
  return words;
}

/// A word for a bash script: bare when it is plainly safe, else single-quoted.
std::string quoted(const std::string& w) {
  const bool safe = !w.empty() && w.find_first_not_of(
                                      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                      "0123456789_./,=:@%+-") == std::string::npos;
  if (safe) return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string joined_words(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : " ") + quoted(w);
  return out;
}

/// The command line after the program's name, without the flags that say where and how this
/// run goes (--out, --resume, --threads, --shard and --slurm's own): what every task runs.
std::vector<std::string> sweep_words(const std::vector<std::string>& argv) {
  static const std::map<std::string, int> dropped = {
      {"--slurm", 1},  {"--slurm-args", 1}, {"--slurm-dry-run", 0}, {"--out", 1},
      {"--resume", 0}, {"--threads", 1},    {"--shard", 1}};
  std::vector<std::string> out;
  for (size_t i = 1; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    const auto it = dropped.find(a.substr(0, a.find('=')));
    if (it == dropped.end()) {
      out.push_back(a);
      continue;
    }
    if (a.find('=') == std::string::npos) i += it->second;  // "--flag value": its value too
  }
  return out;
}

/// The absolute path of this program, for scripts that run on other nodes.
std::string this_program() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("--slurm: cannot find this program's path: " + ec.message());
  return p.string();
}

/// The last line of a program's message, for one line of error.
std::string last_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const size_t nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

/// What the three jobs are made of.
struct Plan {
  std::string kind;
  std::string program;              // absolute
  std::string workdir;              // absolute: every job runs there
  std::string prefix;               // absolute
  int tasks = 1;                    // N
  std::vector<int> pending;         // the shards the array runs (the others are done)
  std::vector<std::string> words;   // the sweep's command line, see sweep_words()
  std::vector<std::string> sbatch;  // --slurm-args
  int cpus = 1;                     // per job
};

std::string jobs_dir(const Plan& p) { return p.prefix + ".slurm"; }

std::string header(const Plan& p, const std::string& name, const std::string& log) {
  return "#!/bin/bash\n#SBATCH --job-name=" + quoted(name) +
         "\n#SBATCH --cpus-per-task=" + std::to_string(p.cpus) +
         "\n#SBATCH --chdir=" + quoted(p.workdir) +
         "\n#SBATCH --output=" + quoted(jobs_dir(p) + "/" + log) + "\n#SBATCH --open-mode=append\n";
}

std::string collect_script(const Plan& p) {
  return header(p, "pushbench-" + p.kind + "-collect", "collect.log") +
         "# The strategies the sweep needs, collected (or checked) once, before its tasks "
         "start.\nexec " +
         quoted(p.program) + " " + joined_words(p.words) +
         " --threads \"${SLURM_CPUS_PER_TASK:-1}\" --collect-only\n";
}

std::string array_script(const Plan& p) {
  std::string ids;
  for (int i : p.pending) ids += (ids.empty() ? "" : ",") + std::to_string(i);
  if (static_cast<int>(p.pending.size()) == p.tasks) ids = "0-" + std::to_string(p.tasks - 1);
  const std::string n = std::to_string(p.tasks);
  return header(p, "pushbench-" + p.kind, "task-%a.log") + "#SBATCH --array=" + ids +
         "\n#SBATCH --requeue\n"
         "# Task i runs shard i/" +
         n +
         " of the sweep; killed and requeued (or submitted again) it goes on from its "
         "journal.\ni=${SLURM_ARRAY_TASK_ID:?this script is a task of a Slurm job array}\nexec " +
         quoted(p.program) + " " + joined_words(p.words) +
         " --threads \"${SLURM_CPUS_PER_TASK:-1}\" --shard \"$i/" + n + "\" --resume --out " +
         quoted(p.prefix + ".shard-") + "\"$i\"" + quoted("-of-" + n) + "\n";
}

std::string merge_script(const Plan& p) {
  std::vector<std::string> files;
  for (int i = 0; i < p.tasks; ++i) files.push_back(shard_prefix(p.prefix, i, p.tasks) + ".json");
  return header(p, "pushbench-" + p.kind + "-merge", "merge.log") +
         "# The shards' results merged into the whole sweep's, once every task is done.\nexec " +
         quoted(p.program) + " experiment merge --out " + quoted(p.prefix) + " " +
         joined_words(files) + "\n";
}

/// The sbatch command for `script`, after the jobs `after` (none: "").
std::vector<std::string> sbatch_command(const Plan& p, const std::string& script,
                                        const std::string& after) {
  std::vector<std::string> c = {"sbatch", "--parsable"};
  c.insert(c.end(), p.sbatch.begin(), p.sbatch.end());
  if (!after.empty()) {
    c.push_back("--dependency=afterok:" + after);
    c.push_back("--kill-on-invalid-dep=yes");  // a failed predecessor cancels it, not parks it
  }
  c.push_back(script);
  return c;
}

/// A shard's journal to start, with its identity.
struct NewJournal {
  int shard;
  std::string path;
  nlohmann::json identity;
};

/// Which shards are left to run, and the journals to start for those that never ran; refuses
/// files of another sweep, and without --resume any.
std::vector<int> pending_shards(const std::string& kind, const ExperimentOptions& o,
                                const std::string& prefix,
                                const std::vector<std::vector<TrialSpec>>& shard_specs,
                                std::vector<NewJournal>& new_journals) {
  std::vector<int> pending;
  for (int i = 0; i < o.slurm; ++i) {
    ExperimentOptions oi = o;
    oi.shard = std::to_string(i) + "/" + std::to_string(o.slurm);
    const nlohmann::json identity = sweep_identity(kind, oi);
    const std::string part = shard_prefix(prefix, i, o.slurm);
    const std::string journal = part + ".partial.jsonl", results = part + ".json";
    const bool has_journal = fs::exists(journal), has_results = fs::exists(results);
    if ((has_journal || has_results) && !o.resume)
      throw InputError((has_journal ? journal : results) +
                       ": a shard of a sweep is there; --resume submits the shards that are not "
                       "done (under the same options), or delete PREFIX.shard-* to start again");
    if (has_journal) {
      const nlohmann::json head = read_journal_head(journal);
      if (head["sweep"] != identity)
        throw InputError(journal + ": a shard of another sweep (" +
                         differing_keys(head["sweep"], identity) + " differ)");
      pending.push_back(i);
      continue;
    }
    if (has_results) {
      if (finished_results(kind, oi, part, shard_specs[i].size())) continue;  // done
      // Not done: the results of an unfinished or another sweep, which the refusal names.
      const ResultsFile r = load_results(results);
      const nlohmann::json id =
          r.meta.value("sweep", nlohmann::json::object()).value("identity", nlohmann::json());
      nlohmann::json want = identity;
      want.erase("shard");
      if (id != want || r.meta.value("shard", std::string()) != oi.shard)
        throw InputError(results + ": the results of another sweep (" + differing_keys(id, want) +
                         " differ); delete it to run that shard again");
      pending.push_back(i);
      continue;
    }
    new_journals.push_back({i, journal, identity});
    pending.push_back(i);
  }
  return pending;
}

}  // namespace

ProgramOutput run_program(const std::vector<std::string>& argv) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) return {};
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]), close(out_pipe[1]);
    return {};
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out_pipe[1]), close(err_pipe[1]);
  ProgramOutput r;
  if (rc == 0) {
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* into[2] = {&r.out, &r.err};
    int open_fds = 2;
    while (open_fds > 0) {
      if (poll(fds, 2, -1) < 0) {
        if (errno == EINTR) continue;
        break;
      }
      for (int k = 0; k < 2; ++k) {
        if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        char buf[4096];
        const ssize_t n = read(fds[k].fd, buf, sizeof buf);
        if (n > 0) {
          into[k]->append(buf, static_cast<size_t>(n));
        } else if (n == 0 || errno != EINTR) {
          fds[k].fd = -1;
          --open_fds;
        }
      }
    }
    int ws = 0;
    while (waitpid(pid, &ws, 0) < 0 && errno == EINTR) {
    }
    r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
  } else {
    r.err = std::strerror(rc);
  }
  close(out_pipe[0]), close(err_pipe[0]);
  return r;
}

void check_slurm_flags(const ExperimentOptions& o) {
  if (o.slurm < 0) throw InputError("--slurm: the number of array tasks must be at least 1");
  if (o.slurm == 0) {
    if (o.slurm_dry_run) throw InputError("--slurm-dry-run: goes with --slurm N");
    if (!o.slurm_args.empty()) throw InputError("--slurm-args: goes with --slurm N");
    return;
  }
  if (o.shard != "0/1")
    throw InputError("--shard: --slurm " + std::to_string(o.slurm) +
                     " divides the whole sweep itself; give one or the other");
  if (o.collect_only)
    throw InputError("--collect-only: the Slurm collection job runs it; not with --slurm");
  if (o.slurm > 10000) throw InputError("--slurm: at most 10000 tasks");
  sbatch_flags(o.slurm_args);  // bad flags before anything is loaded
}

void submit_slurm(const std::string& kind, const ExperimentOptions& o,
                  const std::vector<TrialSpec>& specs) {
  if (static_cast<size_t>(o.slurm) > specs.size())
    throw InputError("--slurm " + std::to_string(o.slurm) + ": the sweep has " +
                     std::to_string(specs.size()) + " trials; give at most " +
                     std::to_string(specs.size()) + " tasks");
  Plan p;
  p.kind = kind;
  p.program = this_program();
  p.workdir = fs::current_path().string();
  p.prefix = fs::absolute(sweep_prefix(kind, o)).lexically_normal().string();
  p.tasks = o.slurm;
  p.words = sweep_words(o.argv);
  p.sbatch = sbatch_flags(o.slurm_args);
  p.cpus = o.threads > 0 ? o.threads : 1;
  // Each shard's trials: trial k of the whole sweep is shard k % N's.
  std::vector<std::vector<TrialSpec>> shard_specs(o.slurm);
  for (size_t k = 0; k < specs.size(); ++k) shard_specs[k % o.slurm].push_back(specs[k]);
  std::vector<NewJournal> new_journals;
  p.pending = pending_shards(kind, o, p.prefix, shard_specs, new_journals);

  const std::string dir = jobs_dir(p);
  const std::string collect = dir + "/collect.sh", array = dir + "/array.sh",
                    merge = dir + "/merge.sh";
  if (o.slurm_dry_run) {
    std::printf("# --slurm-dry-run: the jobs that --slurm %d submits (nothing is written)\n",
                o.slurm);
    std::printf("\n# %s, submitted as:\n#   %s\n%s", collect.c_str(),
                joined_words(sbatch_command(p, collect, "")).c_str(), collect_script(p).c_str());
    if (!p.pending.empty())
      std::printf("\n# %s, submitted as:\n#   %s\n%s", array.c_str(),
                  joined_words(sbatch_command(p, array, "<collect>")).c_str(),
                  array_script(p).c_str());
    std::printf(
        "\n# %s, submitted as:\n#   %s\n%s", merge.c_str(),
        joined_words(sbatch_command(p, merge, p.pending.empty() ? "<collect>" : "<array>")).c_str(),
        merge_script(p).c_str());
    return;
  }

  // The journals first, so that every shard's count is known from the start (status) and a
  // task whose inputs changed since is refused with the reason.
  const bool had_dir = fs::exists(dir);
  for (const NewJournal& j : new_journals) {
    make_parent_directories(j.path);
    SweepJournal(j.path, j.identity, shard_specs[j.shard], false);
  }
  // A submission that fails leaves things as they were: no journal of a shard never submitted.
  auto undo = [&] {
    std::error_code ec;
    for (const NewJournal& j : new_journals) fs::remove(j.path, ec);
    if (!had_dir) fs::remove_all(dir, ec);
  };
  make_parent_directories(collect);
  write_file(collect, collect_script(p));
  if (!p.pending.empty()) write_file(array, array_script(p));
  write_file(merge, merge_script(p));

  std::vector<std::string> submitted;
  auto submit = [&](const std::string& script, const std::string& after) {
    const std::vector<std::string> cmd = sbatch_command(p, script, after);
    const ProgramOutput r = run_program(cmd);
    const std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
    if (r.status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
      // Leave nothing half-submitted.
      for (const auto& j : submitted) run_program({"scancel", j});
      undo();
      if (r.status < 0)
        throw InputError("--slurm: cannot run sbatch (" + r.err +
                         "); --slurm needs a Slurm login node, --slurm-dry-run shows the jobs");
      throw InputError("--slurm: sbatch refused " + script + ": " +
                       last_line(r.err.empty() ? r.out : r.err));
    }
    submitted.push_back(id);
    return id;
  };
  const std::string collect_id = submit(collect, "");
  const std::string array_id = p.pending.empty() ? "" : submit(array, collect_id);
  const std::string merge_id = submit(merge, p.pending.empty() ? collect_id : array_id);
  nlohmann::json jobs = {{"collect", collect_id}, {"array", array_id},    {"merge", merge_id},
                         {"tasks", o.slurm},      {"pending", p.pending}, {"prefix", p.prefix}};
  write_file(dir + "/jobs.json", jobs.dump(1) + "\n");
  std::string tasks;
  for (int i : p.pending) tasks += (tasks.empty() ? "" : ",") + std::to_string(i);
  std::printf("submitted %s: collection job %s, array job %s (tasks %s of %d), merge job %s\n",
              kind.c_str(), collect_id.c_str(), array_id.empty() ? "none" : array_id.c_str(),
              tasks.empty() ? "none" : tasks.c_str(), o.slurm, merge_id.c_str());
  std::printf("follow it: pushbench experiment status %s --watch\n", sweep_prefix(kind, o).c_str());
}

}  // namespace pushbench::app
