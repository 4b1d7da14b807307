#include "engine/scene/assets.h"

#include <algorithm>
#include <cctype>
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

namespace {

[[noreturn]] void unknown_asset(const std::string& name, const std::string& kind) {
  std::error_code ec;
  std::string known;
  for (const auto& e : fs::directory_iterator(fs::path(asset_dir()) / kind, ec))
    if (e.path().extension() == ".json")
      known += (known.empty() ? "" : ", ") + e.path().stem().string();
  throw InputError("unknown " + kind.substr(0, kind.size() - 1) + " '" + name +
                   "' (known: " + (known.empty() ? "none found in " + asset_dir() : known) + ")");
}

}  // namespace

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
  unknown_asset(name, kind);
}

bool is_plain_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || !std::isalnum(static_cast<unsigned char>(name[0])))
    return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_')
      return false;
  return name.find("..") == std::string::npos;
}

std::string resolve_asset_name(const std::string& name, const std::string& kind) {
  const std::string what = kind.substr(0, kind.size() - 1);  // "object", "scene"
  if (!is_plain_name(name))
    throw InputError(what + " '" + name + "' is not an asset name (" + kPlainNameRule + ")");
  std::error_code ec;
  const fs::path dir = fs::path(asset_dir()) / kind;
  const fs::path p = dir / (name + ".json");
  const fs::file_status st = fs::symlink_status(p, ec);
  if (ec || !fs::exists(st)) unknown_asset(name, kind);
  if (fs::is_symlink(st)) {
    // A link may point elsewhere inside the directory, never out of it.
    const fs::path target = fs::canonical(p, ec), root = fs::canonical(dir, ec);
    const auto [end, at] = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
    if (ec || end != root.end())
      throw InputError(what + " '" + name + "': " + p.string() + " is a link out of " +
                       dir.string());
  }
  if (!fs::is_regular_file(p, ec)) throw InputError(what + " '" + name + "': not a file");
  if (fs::file_size(p, ec) > kMaxAssetBytes)
    throw InputError(what + " '" + name + "': " + p.string() + " is over " +
                     std::to_string(kMaxAssetBytes >> 20) + " MiB");
  return p.string();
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
