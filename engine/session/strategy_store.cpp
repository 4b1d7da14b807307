#include "engine/session/strategy_store.h"

#include <filesystem>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace pushbench {

namespace fs = std::filesystem;

void StrategyStore::load(const std::string& path, const std::string& object,
                         const std::function<void(const std::string&)>& note) {
  strategy_ = PushStrategy{};
  path_ = path;
  dirty_ = false;
  if (!fs::exists(path_)) {
    note(path_ + ": no strategy yet (collect one)");
    return;
  }
  std::string warning;
  strategy_ = load_strategy(path_, &warning);  // throws InputError naming the line
  if (!warning.empty()) note(warning);
  const auto named = strategy_.meta.find("object");
  if (named != strategy_.meta.end() && named->second != object)
    throw InputError(path_ + ": collected for '" + named->second + "', not '" + object + "'");
  note("strategy " + path_ + ": " + std::to_string(strategy_.samples.size()) + " samples");
}

void StrategyStore::use(PushStrategy strategy, const std::string& path) {
  strategy_ = std::move(strategy);
  path_ = path;
  dirty_ = false;
}

void StrategyStore::save() const {
  make_parent_directories(path_);
  save_strategy(strategy_, path_);
}

}  // namespace pushbench
