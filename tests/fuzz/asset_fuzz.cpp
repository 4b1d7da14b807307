// libFuzzer target: the object and scene readers on any bytes. The first byte picks the reader
// (even: object, odd: scene); the rest is the file's text. A reader may only accept (and then
// its definition must validate) or throw InputError; nothing else, no crash, no UB.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"
#include "fuzz_outcome.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace pushbench;
  if (size < 1) return fuzz::report("empty"), 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      const ObjectDef o = parse_object(text, "fuzz.json");
      if (!validate(o, "fuzz.json").empty()) std::abort();  // accepted means valid
      fuzz::report("accepted object");
    } else {
      const SceneDef s = parse_scene(text, "fuzz.json");
      if (!validate(s, "fuzz.json").empty()) std::abort();
      fuzz::report("accepted scene");
    }
  } catch (const InputError&) {
    fuzz::report("rejected");
  }
  return 0;
}
