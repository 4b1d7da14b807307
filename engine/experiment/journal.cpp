#include "engine/experiment/journal.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "engine/core/error.h"
#include "engine/experiment/results.h"

namespace pushbench {

namespace {
using SpecKey = std::tuple<std::string, std::string, std::string, std::string, int, int>;
SpecKey key_of(const TrialSpec& s) {
  return {s.scene, s.object, s.start, s.method, s.trial, s.samples};
}
/// The journal's first line: the sweep's options and how many trials it has.
std::string head_line(const nlohmann::json& options, size_t trials) {
  return nlohmann::json{{"sweep", options}, {"trials", trials}}.dump() + "\n";
}
}  // namespace

std::string differing_keys(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_object() || !b.is_object()) return a == b ? "" : "its options";
  std::string keys;
  auto add = [&](const std::string& k) {
    keys += (keys.empty() ? "" : ", ") +
            (k == "input_files" ? std::string("input_files (the scene or object files were edited)")
                                : k);
  };
  for (const auto& [k, v] : a.items())
    if (!b.contains(k) || b[k] != v) add(k);
  for (const auto& [k, v] : b.items())
    if (!a.contains(k)) add(k);
  return keys;
}

nlohmann::json journal_head(const std::string& line, const std::string& path) {
  nlohmann::json head = nlohmann::json::parse(line, nullptr, false);
  if (!head.is_object() || !head.contains("sweep"))
    throw InputError(path +
                     ":1: not a sweep journal (no \"sweep\" line); delete it to start again");
  return head;
}

nlohmann::json read_journal_head(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return journal_head(line, path);
}

SweepJournal::SweepJournal(std::string path, const nlohmann::json& options,
                           const std::vector<TrialSpec>& specs, bool resume, WallClock clock)
    : path_(std::move(path)), specs_(specs), clock_(std::move(clock)) {
  namespace fs = std::filesystem;
  const bool exists = fs::exists(path_);
  if (exists && !resume)
    throw InputError(
        path_ +
        ": an interrupted run of this sweep left its trials here; --resume continues it, or "
        "delete the file to start again");
  if (exists) {
    std::ifstream in(path_);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    const nlohmann::json head = journal_head(lines.empty() ? "" : lines[0], path_);
    if (head.at("sweep") != options)
      throw InputError(path_ + ": was started with other options (" +
                       differing_keys(head.at("sweep"), options) + " differ: it has " +
                       head.at("sweep").dump() + "); delete it or rerun with those");
    std::map<SpecKey, const TrialSpec*> wanted;
    std::vector<std::string> kept;  // the lines taken up, as they were written
    for (const TrialSpec& s : specs_) wanted[key_of(s)] = &s;
    for (size_t i = 1; i < lines.size(); ++i) {
      const std::string where = path_ + ":" + std::to_string(i + 1);
      const nlohmann::json j = nlohmann::json::parse(lines[i], nullptr, false);
      if (j.is_discarded()) {
        // A crash while writing leaves at most the last line half-written.
        if (i + 1 == lines.size()) {
          spdlog::warn("{}: dropping a half-written last line", where);
          break;
        }
        throw InputError(where + ": invalid JSON; delete the journal to start again");
      }
      TrialOutcome t = trial_from_json(j, where, 0);
      const auto it = wanted.find(key_of(t.spec));
      if (it == wanted.end() || it->second->seed != t.spec.seed)
        throw InputError(where + ": trial " + t.spec.object + " " + t.spec.start + " " +
                         t.spec.method + " #" + std::to_string(t.spec.trial) +
                         " is not one of this sweep's");
      wanted.erase(it);
      done_.push_back(std::move(t));
      kept.push_back(lines[i]);
    }
    // Rewrite what was read, so that a dropped half line does not stay in the middle.
    std::string text = head_line(options, specs_.size());
    for (const std::string& line : kept) text += line + "\n";
    write_file_atomically(path_, text);
    out_ = std::make_unique<SyncedAppender>(path_, false);
  } else {
    out_ = std::make_unique<SyncedAppender>(path_, true);
    out_->write(head_line(options, specs_.size()));
  }
}

std::vector<TrialSpec> SweepJournal::remaining() const {
  std::map<SpecKey, bool> have;
  for (const TrialOutcome& t : done_) have[key_of(t.spec)] = true;
  std::vector<TrialSpec> out;
  for (const TrialSpec& s : specs_)
    if (!have.count(key_of(s))) out.push_back(s);
  return out;
}

void SweepJournal::record(const TrialOutcome& t) {
  nlohmann::json j = trial_json(t);
  if (clock_) j["at"] = std::round(clock_() * 1000.0) / 1000.0;  // ms are enough for a rate
  out_->write(j.dump() + "\n");
}

std::vector<TrialOutcome> SweepJournal::all(const std::vector<TrialOutcome>& fresh) const {
  std::map<SpecKey, const TrialOutcome*> by;
  for (const TrialOutcome& t : done_) by[key_of(t.spec)] = &t;
  for (const TrialOutcome& t : fresh) by[key_of(t.spec)] = &t;
  std::vector<TrialOutcome> out;
  for (const TrialSpec& s : specs_)
    if (const auto it = by.find(key_of(s)); it != by.end()) out.push_back(*it->second);
  return out;
}

void SweepJournal::remove() {
  out_.reset();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace pushbench
