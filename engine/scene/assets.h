// Resolves `--object NAME` / `--scene NAME` to a file: an asset name or a path.
#pragma once

#include <cstdint>
#include <string>

namespace pushbench {

/// Directory holding objects/ and scenes/: $PUSHBENCH_ASSETS, else the source tree's assets/.
std::string asset_dir();
/// A path to the file for `name_or_path` of kind "objects" or "scenes". A value that names an
/// existing file (or contains '/' or ends in .json) is a path; otherwise assets/<kind>/<name>.json.
/// Throws InputError listing the known names when nothing matches.
std::string resolve_asset(const std::string& name_or_path, const std::string& kind);
/// An object's, a scene's or an asset's name is plain: 1 to 64 of letters, digits, '.', '-' and
/// '_', beginning with a letter or a digit, no "..": never a path, and safe as a file's name.
bool is_plain_name(const std::string& name);
/// What a plain name is, in words, for the errors that refuse one.
inline constexpr const char* kPlainNameRule =
    "1 to 64 letters, digits, '.', '-' or '_', beginning with a letter or a digit, no path";
/// Asset files read for the API are at most this large (bytes).
inline constexpr std::uintmax_t kMaxAssetBytes = 1 << 20;
/// The file of asset `name` of kind "objects" or "scenes", for names that come from a network
/// client: only a plain name listed under the asset directory, never a path or a file of the
/// working directory, no symbolic link that leads out of the directory, at most kMaxAssetBytes.
/// Throws InputError saying which rule the name breaks, or listing the known names.
std::string resolve_asset_name(const std::string& name, const std::string& kind);
/// Reads a whole text file; throws InputError naming the file when it cannot.
std::string read_text_file(const std::string& path);

}  // namespace pushbench
