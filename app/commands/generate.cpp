// pushbench generate-objects and generate-scenes: random objects and obstacle layouts for the
// held-out tests, as object and scene files.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli.h"
#include "engine/core/atomic_file.h"
#include "engine/deliver/admission.h"
#include "engine/deliver/difficulty.h"
#include "engine/experiment/sweep.h"
#include "engine/scene/assets.h"
#include "engine/scene/object_def.h"
#include "engine/scene/random_object.h"
#include "engine/scene/random_scene.h"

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

struct SceneGenOptions {
  int count = 20;
  std::string family = "mixed";
  uint64_t seed = 1;
  std::string out;
  std::string base = "fig10";  // robot, camera, tracking and physics
  unsigned iterations = 100000;
  int attempts = 200;
  bool force = false;
};

int run_generate_scenes(const SceneGenOptions& o) {
  if (o.count < 1 || o.count > 100)
    throw InputError("--count: must be in [1, 100], got " + std::to_string(o.count));
  if (o.iterations < 1000 || o.iterations > 10000000)
    throw InputError("--iterations: must be in [1000, 10000000], got " +
                     std::to_string(o.iterations));
  if (o.attempts < 1 || o.attempts > 10000)
    throw InputError("--attempts: must be in [1, 10000], got " + std::to_string(o.attempts));
  const std::optional<LayoutFamily> family = parse_family(o.family);
  if (!family) {
    std::string known;
    for (LayoutFamily f : layout_families())
      known += (known.empty() ? "" : ", ") + std::string(family_name(f));
    throw InputError("--family: must be one of " + known + ", got '" + o.family + "'");
  }
  // The mixed family's goals keep the robot's room all round, as they always have; the hard
  // families put goals beside walls and in corners, where the rule asks 2 cm.
  const double goal_clearance = *family == LayoutFamily::kMixed ? kPlanClearance : 0.0;
  const SceneDef base = load_scene(resolve_asset(o.base, "scenes"));
  std::vector<ObjectDef> objects;
  for (const std::string& n : paper_objects())
    objects.push_back(load_object(resolve_asset(n, "objects")));
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw InputError("--out: " + o.out + ": cannot create directory: " + ec.message());
  auto path_of = [&](int i) {
    return (fs::path(o.out) / (layout_name(*family, o.seed, i) + ".json")).string();
  };
  for (int i = 0; i < o.count && !o.force; ++i)
    if (fs::exists(path_of(i), ec))
      throw InputError(path_of(i) + " exists; give --force to overwrite it");
  for (int i = 0; i < o.count; ++i) {
    bool written = false;
    for (int attempt = 0; attempt < o.attempts && !written; ++attempt) {
      const RandomScene r = random_scene(base, *family, o.seed, i, attempt);
      if (r.scene.obstacles.empty() || !validate(r.scene, path_of(i)).empty()) continue;
      if (!layout_problem(r.scene, objects, o.iterations, goal_clearance).empty()) continue;
      // The mixed family's descriptions are what they were; the hard ones say how hard.
      std::string description = r.description;
      if (*family != LayoutFamily::kMixed)
        description += "; " + layout_difficulty(r.scene, objects, r.pocket_depth, o.iterations);
      const std::string text = scene_json_text(r.scene, description);
      parse_scene(text, path_of(i));  // what is written reads back valid
      write_file_atomically(path_of(i), text);
      std::printf("wrote %s (draw %d): %s\n", path_of(i).c_str(), attempt + 1, description.c_str());
      std::fflush(stdout);
      written = true;
    }
    if (!written)
      throw InputError("--attempts: layout " + std::to_string(i) + " of family " + o.family +
                       ", seed " + std::to_string(o.seed) + ": no draw of " +
                       std::to_string(o.attempts) +
                       " admits every paper object from every start; raise --attempts");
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

  auto g = std::make_shared<SceneGenOptions>();
  CLI::App* sc = app.add_subcommand(
      "generate-scenes",
      "Random obstacle layouts no rule was tuned on: tables of the paper's size and larger with "
      "walls from the edges and free-standing ones, gaps narrow to wide, L and U walls, pockets, "
      "dead ends and clutter; starts A-F and a goal, each checked to admit a way for every paper "
      "object (the planner with a generous budget); one scene file each (genSEED-NN.json, or "
      "FAMILYSEED-NN.json for the hard families). Seed 1 is the tuning set, seed 2 the report "
      "set.");
  sc->add_option("--count", g->count, "How many layouts")->capture_default_str();
  sc->add_option("--family", g->family,
                 "mixed (genSEED-NN: one to three elements of every kind) | snake (walls from "
                 "alternating edges) | pocket (the goal deep in a U that opens away from the "
                 "starts) | beside (the goal beside a wall, in an L's corner or the table's) | "
                 "dead-end (U's open towards the starts on the straight way); the hard ones "
                 "state their difficulty in the description")
      ->capture_default_str();
  add_seed_option(sc, g->seed, "Seed of the set: the same seed gives the same layouts");
  sc->add_option("--out", g->out, "Directory to write them into")->required();
  sc->add_option("--base", g->base, "Scene whose robot, camera, tracking and physics they take")
      ->capture_default_str();
  sc->add_option("--iterations", g->iterations,
                 "Planner iterations per start and object when checking a layout")
      ->capture_default_str();
  sc->add_option("--attempts", g->attempts, "Draws per layout before giving up")
      ->capture_default_str();
  sc->add_flag("--force", g->force, "Overwrite scene files already there");
  sc->callback([g, &action] { action = [g] { return run_generate_scenes(*g); }; });
}

}  // namespace pushbench::app
