// The session's strategy and the file it lives in: loaded when the session starts or the object
// changes, appended to row by row while a collection runs, saved whole when a job changes it.
#pragma once

#include <functional>
#include <string>

#include "engine/strategy/strategy.h"

namespace pushbench {

class StrategyStore {
 public:
  /// Reads `path` for `object`: no file there is an empty strategy (the user is told to collect
  /// one); a file collected for another object is refused (InputError naming it). `note` gets
  /// what the user should read.
  void load(const std::string& path, const std::string& object,
            const std::function<void(const std::string&)>& note);
  /// Uses `strategy` (given, not read) and keeps it at `path`.
  void use(PushStrategy strategy, const std::string& path);
  /// Saves the strategy whole at its path (atomically), its directory made.
  void save() const;
  PushStrategy& strategy() { return strategy_; }
  const PushStrategy& strategy() const { return strategy_; }
  const std::string& path() const { return path_; }
  /// Samples were added since the strategy was last published.
  bool dirty() const { return dirty_; }
  void set_dirty(bool dirty) { dirty_ = dirty; }

 private:
  PushStrategy strategy_;
  std::string path_;
  bool dirty_ = false;
};

}  // namespace pushbench
