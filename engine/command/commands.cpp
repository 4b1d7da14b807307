#include "engine/command/commands.h"

namespace pushbench {

const char* command_name(Command::Kind k) {
  switch (k) {
    case Command::Kind::kDeliver:
      return "deliver";
    case Command::Kind::kCollect:
      return "collect";
    case Command::Kind::kStop:
      return "stop";
    case Command::Kind::kReset:
      return "reset";
    case Command::Kind::kObject:
      return "object";
    case Command::Kind::kScene:
      return "scene";
    case Command::Kind::kStrategy:
      return "strategy";
    case Command::Kind::kParams:
      return "params";
  }
  return "?";
}

}  // namespace pushbench
