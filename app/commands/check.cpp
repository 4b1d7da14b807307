// pushbench check: validate object and scene files, printing every problem.
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/scene/assets.h"
#include "engine/scene/object_def.h"
#include "engine/scene/scene_def.h"

namespace pushbench::app {

namespace {
struct CheckOptions {
  std::vector<std::string> files;
  bool json = false;
};

/// Object or scene? Decided by the keys it has, so files can live anywhere.
std::string kind_of(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return "";
  if (j.contains("outline") || j.contains("marker")) return "object";
  if (j.contains("table") || j.contains("start") || j.contains("robot")) return "scene";
  return "unknown";
}

int run_check(const CheckOptions& o) {
  nlohmann::json out = nlohmann::json::array();
  bool all_ok = true;
  for (const auto& f : o.files) {
    nlohmann::json entry = {
        {"file", f}, {"kind", ""}, {"valid", false}, {"problems", nlohmann::json::array()}};
    std::vector<Problem> problems;
    std::string name;
    try {
      const std::string text = read_text_file(f);
      std::string kind = kind_of(text);
      if (kind == "unknown") {
        problems.push_back(
            {f, "", "neither an object (needs \"outline\") nor a scene (needs \"table\")"});
      } else if (kind == "scene") {
        name = parse_scene(text, f).name;
      } else {
        kind = "object";  // also for unparsable text: the object parser reports line and column
        name = parse_object(text, f).name;
      }
      entry["kind"] = kind;
    } catch (const InputError& e) {
      problems = e.problems().empty() ? std::vector<Problem>{{f, "", e.what()}} : e.problems();
    }
    for (const auto& p : problems)
      entry["problems"].push_back({{"field", p.field}, {"reason", p.reason}});
    entry["valid"] = problems.empty();
    all_ok = all_ok && problems.empty();
    if (!o.json) {
      if (problems.empty())
        std::printf("ok      %s (%s '%s')\n", f.c_str(), entry["kind"].get<std::string>().c_str(),
                    name.c_str());
      // Problems go to stderr, where errors belong; stdout keeps the files that passed.
      for (const auto& p : problems) std::fprintf(stderr, "INVALID %s\n", p.to_string().c_str());
    }
    out.push_back(entry);
  }
  // A file name or message that is not UTF-8 is printed with U+FFFD, not refused.
  if (o.json)
    std::cout << nlohmann::json{{"files", out}, {"valid", all_ok}}.dump(
                     2, ' ', false, nlohmann::json::error_handler_t::replace)
              << "\n";
  return all_ok ? kOk : kBadInput;
}
}  // namespace

void register_check(CLI::App& app, Action& action) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* c = app.add_subcommand("check",
                                   "Validate object and scene files; print each problem "
                                   "with file, field and reason. Exit 0 if all valid, else 2.");
  c->add_option("files", o->files, "Object or scene JSON files")->required();
  add_json_flag(c, o->json);
  c->callback([o, &action] { action = [o] { return run_check(*o); }; });
}

}  // namespace pushbench::app
