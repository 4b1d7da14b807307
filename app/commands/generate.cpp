// pushbench generate-objects: random objects for the held-out test, as object files.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli.h"
#include "engine/core/atomic_file.h"
#include "engine/scene/object_def.h"
#include "engine/scene/random_object.h"

namespace fs = std::filesystem;

namespace pushbench::app {

namespace {
struct GenerateOptions {
  int count = 10;
  uint64_t seed = 1;
  std::string out;
  bool force = false;
};

nlohmann::json object_json(const ObjectDef& d, uint64_t seed, int index) {
  auto pt = [](Vec2 p) { return nlohmann::json::array({p.x, p.y}); };
  nlohmann::json outline = nlohmann::json::array();
  for (Vec2 v : d.outline) outline.push_back(pt(v));
  nlohmann::json regions = nlohmann::json::array();
  for (const MassRegion& r : d.mass_distribution)
    regions.push_back({{"at", pt(r.at)}, {"radius", r.radius}, {"factor", r.factor}});
  return {{"name", d.name},
          {"description", "Random object " + std::to_string(index) + " of seed " +
                              std::to_string(seed) + " (pushbench generate-objects)"},
          {"outline", outline},
          {"mass", d.mass},
          {"mass_distribution", regions},
          {"ground_friction", d.ground_friction},
          {"contact_friction", d.contact_friction},
          {"marker",
           {{"id", d.marker.id},
            {"at", pt(d.marker.at)},
            {"angle", d.marker.angle},
            {"size", d.marker.size}}}};
}

int run_generate(const GenerateOptions& o) {
  if (o.count < 1 || o.count > 100)
    throw InputError("--count: must be in [1, 100], got " + std::to_string(o.count));
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw InputError(o.out + ": cannot create directory: " + ec.message());
  // Refuse before writing anything: a half-replaced set would mix two seeds.
  for (int i = 0; i < o.count && !o.force; ++i) {
    const fs::path p = fs::path(o.out) / random_object(o.seed, i).name;
    if (fs::exists(p.string() + ".json", ec))
      throw InputError(p.string() + ".json exists; give --force to overwrite it");
  }
  for (int i = 0; i < o.count; ++i) {
    const ObjectDef d = random_object(o.seed, i);
    const std::string path = (fs::path(o.out) / (d.name + ".json")).string();
    const std::string text = object_json(d, o.seed, i).dump(2) + "\n";
    parse_object(text, path);  // what is written reads back valid
    write_file_atomically(path, text);
    const double across = extent(d.outline);
    std::printf("wrote %s: %zu vertices, %.0f cm across, %.2f kg\n", path.c_str(), d.outline.size(),
                across * 100.0, d.mass);
  }
  return kOk;
}
}  // namespace

void register_generate(CLI::App& app, Action& action) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* c = app.add_subcommand(
      "generate-objects",
      "Random objects no parameter was tuned on: simple polygons 10-25 cm across with a random "
      "mass distribution and marker place, seeded; one object file each (unseen-NN.json).");
  c->add_option("--count", o->count, "How many")->capture_default_str();
  add_seed_option(c, o->seed, "Seed of the set: the same seed gives the same objects");
  c->add_option("--out", o->out, "Directory to write them into")->required();
  c->add_flag("--force", o->force, "Overwrite object files already there");
  c->callback([o, &action] { action = [o] { return run_generate(*o); }; });
}

}  // namespace pushbench::app
