// Resolves `--object NAME` / `--scene NAME` to a file: an asset name or a path.
#pragma once

#include <string>

namespace pushbench {

/// Directory holding objects/ and scenes/: $PUSHBENCH_ASSETS, else the source tree's assets/.
std::string asset_dir();
/// A path to the file for `name_or_path` of kind "objects" or "scenes". A value that names an
/// existing file (or contains '/' or ends in .json) is a path; otherwise assets/<kind>/<name>.json.
/// Throws InputError listing the known names when nothing matches.
std::string resolve_asset(const std::string& name_or_path, const std::string& kind);
/// Reads a whole text file; throws InputError naming the file when it cannot.
std::string read_text_file(const std::string& path);

}  // namespace pushbench
