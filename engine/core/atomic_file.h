// Whole-file writes that never leave a half-written file under the final name.
#pragma once

#include <string>

namespace pushbench {

/// Writes `text` to a temp file beside `path`, fsyncs it, renames it over `path` and fsyncs the
/// directory. Throws InputError naming `path` when any step fails; the temp file is removed.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace pushbench
