// Which off-screen GL implementation renders: OSMesa (default) or EGL surfaceless.
#pragma once

#include <string>

namespace pushbench::render {

enum class GlBackend { kOsMesa, kEgl };

/// "osmesa" | "egl" -> backend; throws InputError naming `what` otherwise.
GlBackend parse_backend(const std::string& name, const std::string& what);
const char* backend_name(GlBackend b);
/// The backend named by $PUSHBENCH_GL ("osmesa" or "egl"), else OSMesa.
GlBackend default_backend();

}  // namespace pushbench::render
