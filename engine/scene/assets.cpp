#include "engine/scene/assets.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"

namespace fs = std::filesystem;

namespace pushbench {

std::string asset_dir() {
  if (const char* env = std::getenv("PUSHBENCH_ASSETS"); env && *env) return env;
  return PUSHBENCH_ASSET_DIR;
}

std::string resolve_asset(const std::string& name, const std::string& kind) {
  std::error_code ec;
  const bool looks_like_path =
      name.find('/') != std::string::npos || (name.size() > 5 && name.ends_with(".json"));
  if (looks_like_path || fs::is_regular_file(name, ec)) {
    if (!fs::is_regular_file(name, ec))
      throw InputError(name + ": no such file (--" + kind.substr(0, kind.size() - 1) + ")");
    return name;
  }
  const fs::path p = fs::path(asset_dir()) / kind / (name + ".json");
  if (fs::is_regular_file(p, ec)) return p.string();
  std::string known;
  for (const auto& e : fs::directory_iterator(fs::path(asset_dir()) / kind, ec))
    if (e.path().extension() == ".json")
      known += (known.empty() ? "" : ", ") + e.path().stem().string();
  throw InputError("unknown " + kind.substr(0, kind.size() - 1) + " '" + name +
                   "' (known: " + (known.empty() ? "none found in " + asset_dir() : known) + ")");
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return ss.str();
}

}  // namespace pushbench
